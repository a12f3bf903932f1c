#pragma once
/// @file
/// The report's plots, drawn from the report document (result.json, "plots" and
/// "flights") and the files it references (each flight's trajectory.csv, relative to the
/// document's folder), never from the analysis objects: `tricert report --from` draws the
/// same plots from the same files. One gnuplot process per plot (reports/gnuplot.h), SVG.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace tricert::reports {

/// The gnuplot script of one entry of doc["plots"] (the image on stdout). `data_root` is
/// the folder the document's relative file names start from. Throws IoError naming the
/// plot for an unknown kind, a missing data file or a missing column.
std::string PlotScript(const nlohmann::ordered_json& doc, const nlohmann::ordered_json& plot,
                       const std::filesystem::path& data_root);

/// Draws every plot of `doc` into out/<plot.file> (atomically), `threads` at once. Every
/// plot is attempted; then one IoError lists each plot that failed and why.
void RenderPlots(const nlohmann::ordered_json& doc, const std::filesystem::path& data_root,
                 const std::filesystem::path& out, int threads);

}  // namespace tricert::reports
