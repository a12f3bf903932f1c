#pragma once
/// @file
/// `tricert tune`'s files (issue 15): serialisation only, every value from the typed
/// results of optimize/tuning.h.
///   gains.toml        one [gains.NAME] table in the scenarios' syntax (position/attitude
///                     tables and per-channel ones; every number in its shortest
///                     round-trip form, so the scenario loader reads the same doubles),
///                     headed by comments: the reproducing command, seed, budget, the
///                     objective before and after
///   tune.json         schema tricert.tune/1 (reports/SCHEMA.md): per channel the box,
///                     the before, paper and tuned gains and their evaluations, the search
///                     (evaluations, wall time, stop reason, the convergence history)
///   convergence.csv   evaluation, then per channel the best objective after it
///   convergence.svg   the same curves (reports/plots.h kind "convergence")
///   table3.md         the paper's Table 3 layout per tuned channel: before, the paper's
///                     after (roll), tricert's after

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimize/tuning.h"
#include "sim/scenario.h"

namespace tricert::reports {

/// What the result does not carry: how it was asked for.
struct TuneProvenance {
  std::string command;        ///< the exact reproducing command line
  std::string scenario_file;  ///< as given on the command line
  int threads{1};             ///< evaluation threads (the result does not depend on them)
};

/// gains.toml's text.
std::string TunedGainsToml(const sim::Scenario& scenario, const optimize::TuneResult& result,
                           const TuneProvenance& provenance);
nlohmann::ordered_json TuneJson(const sim::Scenario& scenario, const optimize::TuneResult& result,
                                const TuneProvenance& provenance);
std::string ConvergenceCsv(const optimize::TuneResult& result);
/// The plot entry of convergence.svg (reports/plots.h kind "convergence").
nlohmann::ordered_json ConvergencePlot(const optimize::TuneResult& result);
std::string Table3Markdown(const sim::Scenario& scenario, const optimize::TuneResult& result);
/// The console summary: per channel before -> tuned gains, objective, ITAE, rho.
std::string TuneText(const sim::Scenario& scenario, const optimize::TuneResult& result,
                     const std::filesystem::path& dir);

/// Every file above (name, contents), the SVG drawn by gnuplot (IoError when it fails).
std::vector<std::pair<std::string, std::string>> TuneOutputFiles(const sim::Scenario& scenario,
                                                                 const optimize::TuneResult& result,
                                                                 const TuneProvenance& provenance);

}  // namespace tricert::reports
