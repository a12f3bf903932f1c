#include "optimize/optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "common/errors.h"
#include "common/validate.h"

namespace tricert::optimize {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Quoted(std::string_view text) {
  std::string q = "\"";
  q.append(text);
  q += '"';
  return q;
}

std::string_view StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kBudget: return "budget";
    case StopReason::kTarget: return "target";
    case StopReason::kTimeLimit: return "time_limit";
    case StopReason::kCancelled: return "cancelled";
  }
  return "budget";
}

void ValidateOrThrow(const Box& box, std::string_view where) {
  if (box.lower.empty()) FailField(where, "lower", "[]", "at least one dimension");
  if (box.upper.size() != box.lower.size()) {
    FailField(where, "upper", std::to_string(box.upper.size()) + " values",
              std::to_string(box.lower.size()) + " (as many as lower)");
  }
  for (std::size_t d = 0; d < box.lower.size(); ++d) {
    const std::string lower = "lower[" + std::to_string(d) + "]", upper = "upper[" + std::to_string(d) + "]";
    Check(where, lower, box.lower[d], Range::Any());
    Check(where, upper, box.upper[d], Range::Any());
    if (!(box.lower[d] < box.upper[d])) {
      FailField(where, upper, FormatNumber(box.upper[d]), "a value > " + lower + " = " + FormatNumber(box.lower[d]));
    }
  }
}

void ValidateOrThrow(const StopRule& stop, std::string_view where) {
  CheckInteger(where, "budget", stop.budget, 1, std::int64_t{1} << 40);
  if (stop.target) Check(where, "target", *stop.target, Range::Any());
  if (stop.time_limit_s) Check(where, "time_limit_s", *stop.time_limit_s, Range::Positive(), "s");
}

void Clamp(const Box& box, std::span<double> x) {
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = std::clamp(x[d], box.lower[d], box.upper[d]);
}

Evaluator::Evaluator(Objective f, const Box& box, const StopRule& stop, int threads)
    : f_(std::move(f)),
      box_(box),
      stop_(stop),
      pool_(std::make_unique<ThreadPool>(threads)),
      best_f_(std::numeric_limits<double>::infinity()),
      start_s_(NowS()) {
  ValidateOrThrow(box_, "box");
  ValidateOrThrow(stop_, "stop");
  history_.reserve(static_cast<std::size_t>(std::min<std::int64_t>(stop_.budget, std::int64_t{1} << 24)));
}

Evaluator::~Evaluator() = default;

std::int64_t Evaluator::Remaining() const { return stop_.budget - evaluations_; }

bool Evaluator::Done() const {
  if (Remaining() <= 0) return true;
  if (to_target_) return true;
  if (stop_.cancel && stop_.cancel->load()) return true;
  return stop_.time_limit_s && NowS() - start_s_ >= *stop_.time_limit_s;
}

std::size_t Evaluator::Evaluate(std::vector<std::vector<double>>& xs, std::vector<double>& fx) {
  const std::size_t n = static_cast<std::size_t>(std::min<std::int64_t>(static_cast<std::int64_t>(xs.size()), std::max<std::int64_t>(Remaining(), 0)));
  fx.resize(std::max(fx.size(), n));
  for (std::size_t i = 0; i < n; ++i) Clamp(box_, xs[i]);
  pool_->ForEach(n, [&](std::size_t i) {
    const double v = f_(std::span<const double>(xs[i]));
    fx[i] = std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
  });
  for (std::size_t i = 0; i < n; ++i) {  // in index order: the history does not depend on the threads
    ++evaluations_;
    if (best_x_.empty() || fx[i] < best_f_) {
      best_x_ = xs[i];
      best_f_ = fx[i];
    }
    history_.push_back(best_f_);
    if (!to_target_ && stop_.target && best_f_ <= *stop_.target) to_target_ = evaluations_;
  }
  return n;
}

OptimizeResult Evaluator::Finish(std::string algorithm) const {
  OptimizeResult r;
  r.algorithm = std::move(algorithm);
  r.best_x = best_x_;
  r.best_f = best_f_;
  r.evaluations = evaluations_;
  r.evaluations_to_target = to_target_;
  r.history = history_;
  r.wall_s = NowS() - start_s_;
  if (to_target_) {
    r.stop = StopReason::kTarget;
  } else if (Remaining() <= 0) {
    r.stop = StopReason::kBudget;
  } else if (stop_.cancel && stop_.cancel->load()) {
    r.stop = StopReason::kCancelled;
  } else {
    r.stop = StopReason::kTimeLimit;
  }
  return r;
}

}  // namespace tricert::optimize
