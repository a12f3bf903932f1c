#pragma once
/// @file
/// The files of `tricert optbench` (optimize/optbench.h), serialisation only:
///  - optbench.json (schema tricert.optbench/1): the settings, the functions and
///    algorithms, every run's best value and error, the statistics per cell, the ranks, IAO
///    against AO, and the timing (the only part that changes from one run to the next);
///  - summary.csv: one row per (function, dim, algorithm);
///  - ranks.md: the Markdown tables for the README (median error per function and
///    algorithm, the mean rank, IAO against AO);
///  - convergence.csv: the median and quartiles over the seeds of the best error at the
///    log-spaced evaluation counts;
///  - convergence_<function>_d<D>.svg: those medians, log-log, one line per algorithm
///    (gnuplot, reports/gnuplot.h).

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimize/optbench.h"

namespace tricert::reports {

nlohmann::ordered_json OptbenchJson(const optimize::OptbenchResult& r);
std::string OptbenchSummaryCsv(const optimize::OptbenchResult& r);
std::string OptbenchRanksMarkdown(const optimize::OptbenchResult& r);
std::string OptbenchConvergenceCsv(const optimize::OptbenchResult& r);
/// The gnuplot script of the convergence plot of (function, dim).
std::string OptbenchPlotScript(const optimize::OptbenchResult& r, std::size_t function, std::size_t dim);
/// The file name of that plot: "convergence_<function>_d<D>.svg".
std::string OptbenchPlotName(const optimize::OptbenchResult& r, std::size_t function, std::size_t dim);
/// Every convergence plot drawn, `threads` gnuplot processes at once: (file name, SVG).
/// Throws IoError listing the plots that failed.
std::vector<std::pair<std::string, std::string>> RenderOptbenchPlots(const optimize::OptbenchResult& r, int threads);

/// A number of a table: 3 significant digits ("1.23e-05", "412", "0").
std::string FormatError(double e);

}  // namespace tricert::reports
