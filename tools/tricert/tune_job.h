#pragma once
/// @file
/// `tricert tune SCENARIO.toml --channel roll|pitch|yaw|altitude|x|y|all [--budget N]
/// --out DIR [--seed S] [--threads N] [--algorithm IAO|AO] [--name NAME]` (issue 15): the
/// gains of one channel, or of all in the order of optimize::TuneOrder, tuned with the
/// (improved) Aquila Optimizer against the objective of the scenario's [tune] table
/// (optimize/tuning.h). Writes DIR/gains.toml, tune.json, convergence.csv,
/// convergence.svg and table3.md as one set (reports/tune_writer.h) and prints a summary.
/// Exit 0 on success, 2 on bad input (every flag through common/validate.h).

#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace tricert::cli {

/// tune's flags as given (the text of the numbers is checked by CheckTuneArgs).
struct TuneArgs {
  std::string scenario;
  std::string channel{"all"};
  std::string budget_text, seed_text, threads_text;
  std::string algorithm{"IAO"};
  std::string name{"IAOBS"};
  std::string out;
  // Filled by CheckTuneArgs:
  std::optional<std::int64_t> budget;   ///< evaluations per channel (default the [tune] budget)
  std::optional<std::uint64_t> seed;    ///< default the [tune] seed
  int threads{0};                       ///< 0: the machine's hardware threads
};

/// Adds the `tune` subcommand to `app`; its flags are written into `args`.
void AddTuneCommand(CLI::App& app, TuneArgs* args);

/// Checks the flags (numbers, choices, the name) through common/validate.h; throws
/// ConfigError naming the flag, its value and what is accepted.
void CheckTuneArgs(TuneArgs* args);

/// Loads the scenario, tunes, writes DIR and prints the summary; returns 0. Throws
/// ConfigError (bad input), IoError, InterruptedError.
int RunTune(const TuneArgs& args);

}  // namespace tricert::cli
