#pragma once
/// @file
/// What every optimiser of optimize/ shares (doc 03, issue 15): a box, an objective, a stop
/// rule with the budget in function evaluations, and a result with the convergence history
/// (the best fitness after each evaluation). The evaluator runs a batch of candidates on a
/// thread pool and records them in index order, so a seed gives the same result bit for bit
/// whatever the number of threads (doc 03 "How the optimiser is judged").

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/parallel.h"

namespace tricert::optimize {

/// Box bounds lower[d] < upper[d], both finite.
struct Box {
  std::vector<double> lower, upper;
  int Dim() const { return static_cast<int>(lower.size()); }
};
/// Throws ConfigError naming "<where>.lower[d]" etc. unless the box is non-empty, finite,
/// with lower < upper in every dimension.
void ValidateOrThrow(const Box& box, std::string_view where);

/// The fitness of one candidate (minimised). Called concurrently from the pool's threads:
/// it must depend only on x (no shared mutable state). NaN counts as +inf (worse than any
/// number), so a failed evaluation never wins.
using Objective = std::function<double(std::span<const double> x)>;

enum class StopReason {
  kBudget,     ///< the evaluation budget is spent
  kTarget,     ///< the best fitness reached StopRule::target
  kTimeLimit,  ///< StopRule::time_limit_s passed (checked between batches: not reproducible)
  kCancelled,  ///< StopRule::cancel was set (SIGINT/SIGTERM)
};
std::string_view StopReasonName(StopReason r);  ///< "budget", "target", "time_limit", "cancelled"

struct StopRule {
  std::int64_t budget{1000};            ///< function evaluations, >= 1
  std::optional<double> target;         ///< stop once best <= target
  std::optional<double> time_limit_s;   ///< stop once the wall time passes it (> 0)
  const std::atomic<bool>* cancel{nullptr};
};
void ValidateOrThrow(const StopRule& stop, std::string_view where);

struct OptimizeResult {
  std::string algorithm;
  std::vector<double> best_x;
  double best_f{0};                     ///< +inf when no evaluation gave a number
  std::int64_t evaluations{0};          ///< evaluations made (every candidate of the last batch)
  /// The first evaluation (1-based) whose best reached StopRule::target, when it did.
  std::optional<std::int64_t> evaluations_to_target;
  StopReason stop{StopReason::kBudget};
  /// history[k] = best fitness after evaluation k + 1 (size = evaluations).
  std::vector<double> history;
  double wall_s{0};
};

/// Evaluates batches of candidates in parallel and keeps the count, the best, the history
/// and the stop rule. Every optimiser of optimize/ evaluates through one.
class Evaluator {
 public:
  /// @param threads  pool size (ThreadCount(threads)); 1 evaluates on the calling thread.
  Evaluator(Objective f, const Box& box, const StopRule& stop, int threads);
  ~Evaluator();

  /// Evaluates xs[0..n) with n = min(xs.size(), Remaining()), clamped to the box first
  /// (the clamped point is what is evaluated and what xs then holds), on the pool; writes
  /// fx[0..n) (NaN replaced by +inf) and records them in index order. Returns n.
  std::size_t Evaluate(std::vector<std::vector<double>>& xs, std::vector<double>& fx);

  /// The budget is spent, the target reached, the time limit passed or cancel set.
  bool Done() const;
  std::int64_t Remaining() const;  ///< budget - evaluations
  std::int64_t evaluations() const { return evaluations_; }
  double best_f() const { return best_f_; }
  const std::vector<double>& best_x() const { return best_x_; }
  const Box& box() const { return box_; }

  /// The result so far, named `algorithm`, with the stop reason.
  OptimizeResult Finish(std::string algorithm) const;

 private:
  Objective f_;
  Box box_;
  StopRule stop_;
  std::unique_ptr<ThreadPool> pool_;
  std::int64_t evaluations_{0};
  double best_f_;
  std::vector<double> best_x_;
  std::optional<std::int64_t> to_target_;
  std::vector<double> history_;
  double start_s_;
};

/// Seconds of the steady clock (the wall times of optimize/'s results).
double NowS();
/// "text" in double quotes, as the messages print a name (appended, not by operator+: GCC 12's
/// -Wrestrict misfires on "\"" + std::string(...)).
std::string Quoted(std::string_view text);

/// x clamped into the box, coordinate by coordinate.
void Clamp(const Box& box, std::span<double> x);

}  // namespace tricert::optimize
