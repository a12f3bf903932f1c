#pragma once
/// @file
/// The optimiser benchmark (issue 15 item 2, doc 03 "How the optimiser is judged"):
/// functions x dimensions x algorithms x seeds, every run with the same budget in function
/// evaluations, and the statistics that answer "does IAO beat plain AO, and where does it
/// stand among the peers, at equal evaluations on shifted functions".
///
/// Runs: every (function, dimension, algorithm, seed) is one job, single threaded
/// (optimize/peers.h RunAlgorithm), the jobs spread over a ThreadPool and their results
/// stored by index: the result does not depend on the number of threads (the wall times
/// aside). Seeds are 1 .. seeds.
///
/// Error: f_best - f*, and below kErrorFloor = 1e-8 it counts as 0 (the CEC 2014 rule; with
/// a bias such as CEC's 100 N an error is anyway not resolved below ~1e-13).
///
/// Statistics per (function, dimension, algorithm), over the seeds: median, first and third
/// quartiles (linear interpolation between order statistics, Hyndman and Fan's type 7, R's
/// and NumPy's default), min, max. Per (function, dimension) the algorithms are ranked by
/// median error (1 = best, ties share the average rank); the mean rank is taken over the
/// functions per dimension and over every (function, dimension). IAO against AO per
/// (function, dimension): Wilcoxon's rank-sum test (Mann-Whitney U) as the verdict and the
/// signed-rank test on the seed pairs (AO and IAO of one seed share their random initial
/// population) beside it, both two-sided with the normal approximation, tie and continuity
/// corrections (adequate at 30 seeds: the exact and normal p differ in the third digit).
///
/// Budget: budget_per_dim x D, default kDefaultBudgetPerDim = 1000 (10000 evaluations at
/// D = 10, 30000 at D = 30). CEC 2014's own rule, 10000 D, would make the default suite
/// about ten times longer (hours on 2 cores). At 1000 D the default suite (26 functions x
/// 2 dims x 9 algorithms x 30 seeds = 14040 runs) took 1054 s wall with 2 threads on the
/// project's 2-core machine while another build shared it (693 s of CPU: CMA-ES 40 % of the
/// run time, pagmo's O(D^2)-per-sample update; GWO 16 %).
///
/// The default suite (DefaultOptbenchFunctions): the seven classic shifted rotated functions
/// and CEC 2014 F1-F5, F7-F11, F13-F18, F20-F22. Left out, still in the registry
/// (--functions cec2014 or all runs them):
///  - F23-F30, the composition functions: f(0) - f* = 200 exactly in pagmo's data, a local
///    optimum at the box centre (benchmark_functions.h), which AO and IAO reach by their
///    pull towards the origin, not by search (measured: both end at 200.0 on F23, F24, F25,
///    F28, F30 where DE, SADE, PSO and CMA-ES end at 300-1300);
///  - F6 (Weierstrass), F12 (Katsuura), F19 (hybrid with Weierstrass): one evaluation by
///    pagmo costs 0.28-1.3 ms at D = 30 (measured), 10-50 times the median of the others
///    (25 us); the three would take longer than the rest of the suite together.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "optimize/benchmark_functions.h"
#include "optimize/optimizer.h"

namespace tricert::optimize {

inline constexpr double kErrorFloor = 1e-8;
inline constexpr std::int64_t kDefaultBudgetPerDim = 1000;

struct OptbenchOptions {
  std::vector<std::string> functions;   ///< registry names (benchmark_functions.h), >= 1
  std::vector<int> dims{10, 30};        ///< each of kBenchmarkDims, >= 1
  std::vector<std::string> algorithms;  ///< peers.h names, >= 1
  int seeds{30};                        ///< runs per cell, seeds 1 .. seeds, in [1, 1000]
  std::int64_t budget_per_dim{kDefaultBudgetPerDim};  ///< budget = this x D evaluations, in [1, 10^6]
  int checkpoints{50};                  ///< log-spaced evaluation counts of the curves, in [2, 1000]
  int threads{0};                       ///< runs at once, in [0, 64] (0: the machine's)
  const std::atomic<bool>* cancel{nullptr};  ///< set: the runs stop, InterruptedError
  /// Called after each run with (runs done, runs in all), one call at a time.
  std::function<void(std::size_t, std::size_t)> progress;
};
/// The full suite: DefaultOptbenchFunctions(), dims 10 and 30, the nine algorithms, 30 seeds.
OptbenchOptions DefaultOptbenchOptions();
/// A few seconds: sphere, rastrigin, cec14_f1 at D = 10, the nine algorithms, 5 seeds,
/// budget 100 D.
OptbenchOptions QuickOptbenchOptions();
/// The functions of the full suite (the file comment says which CEC 2014 functions are left
/// out and why).
const std::vector<std::string>& DefaultOptbenchFunctions();
/// Throws ConfigError naming "where.field" (functions, dims, algorithms, seeds, ...).
void ValidateOrThrow(const OptbenchOptions& o, std::string_view where);

/// Median, quartiles and range of a sample.
struct Summary {
  double median{0}, q1{0}, q3{0}, min{0}, max{0};
};

/// One run.
struct OptbenchRun {
  std::size_t function{0}, dim{0}, algorithm{0};  ///< indices into the options' lists
  std::uint64_t seed{0};
  double best_f{0};
  double error{0};            ///< f_best - f*, 0 below kErrorFloor
  double wall_s{0};
  std::vector<double> curve;  ///< error after checkpoints[dim][k] evaluations (floored)
};

/// One (function, dimension, algorithm) over the seeds.
struct OptbenchCell {
  std::size_t function{0}, dim{0}, algorithm{0};
  Summary error;
  double rank{0};             ///< among the algorithms at this (function, dimension)
  std::vector<double> median_curve, q1_curve, q3_curve;
  double cpu_s{0};            ///< the runs' wall times added
};

/// A two-sided rank test of a against b (normal approximation).
struct RankTest {
  double statistic{0};  ///< rank-sum: U of a; signed-rank: W+ (the rank sum of a - b > 0)
  double z{0};          ///< < 0 when a tends to be smaller (better)
  double p{1};          ///< two-sided
  int n{0};             ///< signed-rank: the non-zero differences; rank-sum: na + nb
};

/// IAO against AO at one (function, dimension).
struct IaoVsAo {
  std::size_t function{0}, dim{0};
  double median_iao{0}, median_ao{0};
  RankTest rank_sum, signed_rank;
  int outcome{0};  ///< +1 IAO better (rank-sum p < 0.05, z < 0), -1 worse, 0 no significant difference
};

struct OptbenchResult {
  OptbenchOptions options;           ///< as run (callbacks cleared)
  std::vector<BenchmarkProblem> problems;  ///< [function * dims + dim] (objectives cleared)
  std::vector<std::int64_t> budgets;       ///< per dim
  std::vector<std::vector<std::int64_t>> checkpoints;  ///< per dim
  std::vector<OptbenchRun> runs;     ///< ordered by function, dim, algorithm, seed
  std::vector<OptbenchCell> cells;   ///< ordered by function, dim, algorithm
  std::vector<std::vector<double>> mean_rank;  ///< [dim][algorithm], over the functions
  std::vector<double> overall_mean_rank;       ///< [algorithm], over every (function, dim)
  std::vector<IaoVsAo> iao_vs_ao;    ///< per (function, dim) when IAO and AO both ran
  double wall_s{0};

  const BenchmarkProblem& Problem(std::size_t function, std::size_t dim) const {
    return problems[function * options.dims.size() + dim];
  }
  const OptbenchCell& Cell(std::size_t function, std::size_t dim, std::size_t algorithm) const {
    return cells[(function * options.dims.size() + dim) * options.algorithms.size() + algorithm];
  }
};

/// Runs the suite. Throws ConfigError (bad options, before any run), InterruptedError.
OptbenchResult RunOptbench(const OptbenchOptions& options);

// The statistics, apart for the tests.

/// The p-quantile, p in [0, 1], of a non-empty sample: linear interpolation between order
/// statistics (type 7: h = (n - 1) p).
double Quantile(std::vector<double> values, double p);
Summary Summarise(std::span<const double> values);
/// Ranks 1 .. n of the values (1 = smallest), tied values sharing their average rank.
std::vector<double> AverageRanks(std::span<const double> values);
/// Wilcoxon rank-sum (Mann-Whitney U) of a against b.
RankTest RankSumTest(std::span<const double> a, std::span<const double> b);
/// Wilcoxon signed-rank of the pairs (a_i, b_i) (zero differences dropped, Wilcoxon's way).
RankTest SignedRankTest(std::span<const double> a, std::span<const double> b);
/// About n log-spaced evaluation counts from 1 to budget, distinct, ascending, the last
/// being budget.
std::vector<std::int64_t> LogCheckpoints(std::int64_t budget, int n);

}  // namespace tricert::optimize
