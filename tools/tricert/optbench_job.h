#pragma once
/// @file
/// `tricert optbench` (issue 15 item 2): the optimiser benchmark of optimize/optbench.h,
/// its flags checked through common/validate.h, its files (reports/optbench_writer.h)
/// committed into --out as one set.

#include <string>

#include "optimize/optbench.h"

namespace tricert::cli {

/// The flags as given; an empty text is the default (of --quick, or of the full suite).
struct OptbenchArgs {
  std::string out;          ///< --out, required
  bool quick{false};        ///< --quick: 3 functions, D = 10, 5 seeds, budget 100 D
  std::string seeds;        ///< --seeds N, in [1, 1000]
  std::string budget_per_dim;  ///< --budget-per-dim N, in [1, 10^6]
  std::string dims;         ///< --dims 10,30: each of 2, 10, 20, 30, 50, 100
  std::string functions;    ///< --functions a,b: registry names, or classic, cec2014, default, all
  std::string algorithms;   ///< --algorithms IAO,AO,...
  std::string threads;      ///< --threads N, in [1, 64] (default: the machine's)
};

/// The options these flags ask for. Throws ConfigError naming the flag and its value, e.g.
/// "--seeds = 0: expected an integer in [1, 1000]", or "--functions = "nope": expected one
/// of sphere, ..." (the names listed).
optimize::OptbenchOptions OptbenchOptionsFrom(const OptbenchArgs& args);

/// Runs the benchmark and writes optbench.json, summary.csv, ranks.md, convergence.csv and
/// the convergence plots into --out (one set, common/output_folder.h); prints ranks.md and
/// the wall time. Progress goes to stderr. Returns 0. Throws ConfigError, IoError,
/// InterruptedError (SIGINT/SIGTERM: nothing is written).
int RunOptbench(const OptbenchArgs& args);

}  // namespace tricert::cli
