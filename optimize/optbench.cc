#include "optimize/optbench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numeric>
#include <string>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/validate.h"
#include "optimize/peers.h"

namespace tricert::optimize {

namespace {

double FloorError(double e) { return e < kErrorFloor ? 0.0 : e; }

/// Two-sided p of a standard normal z.
double TwoSidedP(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

/// (x - mean) with the continuity correction 0.5 towards the mean, over sd.
double CorrectedZ(double x, double mean, double var) {
  if (!(var > 0.0)) return 0.0;
  const double d = x - mean;
  const double c = std::abs(d) <= 0.5 ? 0.0 : d - std::copysign(0.5, d);
  return c / std::sqrt(var);
}

/// Sum over the groups of tied values of t^3 - t (t the group's size); `sorted` ascending.
double TieSum(const std::vector<double>& sorted) {
  double s = 0.0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const double t = static_cast<double>(j - i);
    s += t * t * t - t;
    i = j;
  }
  return s;
}

void CheckNames(std::string_view where, std::string_view field, const std::vector<std::string>& names,
                bool (*known)(std::string_view), const std::string& choices) {
  if (names.empty()) FailField(where, field, "[]", "at least one name");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!known(names[i])) FailField(where, field, Quoted(names[i]), "one of " + choices);
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) FailField(where, field, Quoted(names[i]), "each name once");
    }
  }
}

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& DefaultOptbenchFunctions() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v = ClassicBenchmarkNames();
    for (const char* f : {"cec14_f1", "cec14_f2", "cec14_f3", "cec14_f4", "cec14_f5", "cec14_f7", "cec14_f8", "cec14_f9",
                          "cec14_f10", "cec14_f11", "cec14_f13", "cec14_f14", "cec14_f15", "cec14_f16", "cec14_f17",
                          "cec14_f18", "cec14_f20", "cec14_f21", "cec14_f22"}) {
      v.emplace_back(f);
    }
    return v;
  }();
  return names;
}

OptbenchOptions DefaultOptbenchOptions() {
  OptbenchOptions o;
  o.functions = DefaultOptbenchFunctions();
  o.algorithms = AlgorithmNames();
  return o;
}

OptbenchOptions QuickOptbenchOptions() {
  OptbenchOptions o;
  o.functions = {"sphere", "rastrigin", "cec14_f1"};
  o.dims = {10};
  o.algorithms = AlgorithmNames();
  o.seeds = 5;
  o.budget_per_dim = 100;
  o.checkpoints = 20;
  return o;
}

void ValidateOrThrow(const OptbenchOptions& o, std::string_view where) {
  CheckNames(where, "functions", o.functions, IsBenchmarkName, Join(ClassicBenchmarkNames()) + ", cec14_f1 ... cec14_f30");
  CheckNames(where, "algorithms", o.algorithms, IsAlgorithmName, Join(AlgorithmNames()));
  if (o.dims.empty()) FailField(where, "dims", "[]", "at least one dimension");
  std::string dims;
  for (int d : kBenchmarkDims) dims += (dims.empty() ? "" : ", ") + std::to_string(d);
  for (std::size_t i = 0; i < o.dims.size(); ++i) {
    if (std::find(std::begin(kBenchmarkDims), std::end(kBenchmarkDims), o.dims[i]) == std::end(kBenchmarkDims)) {
      FailField(where, "dims", std::to_string(o.dims[i]), "one of " + dims);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (o.dims[j] == o.dims[i]) FailField(where, "dims", std::to_string(o.dims[i]), "each dimension once");
    }
    for (const auto& f : o.functions) {
      if (!BenchmarkDefinedAt(f, o.dims[i])) {
        FailField(where, "dims", std::to_string(o.dims[i]), "a dimension " + f + " is defined at (not 2)");
      }
    }
  }
  CheckInteger(where, "seeds", o.seeds, 1, 1000);
  CheckInteger(where, "budget_per_dim", o.budget_per_dim, 1, 1000000);
  CheckInteger(where, "checkpoints", o.checkpoints, 2, 1000);
  CheckInteger(where, "threads", o.threads, 0, 64);
}

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) throw std::invalid_argument("Quantile: empty sample");
  std::sort(v.begin(), v.end());
  const double h = static_cast<double>(v.size() - 1) * std::clamp(p, 0.0, 1.0);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size() || h == static_cast<double>(lo)) return v[lo];
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

Summary Summarise(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  Summary s;
  s.median = Quantile(v, 0.5);
  s.q1 = Quantile(v, 0.25);
  s.q3 = Quantile(v, 0.75);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::vector<double> AverageRanks(std::span<const double> values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    const double r = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) ranks[order[k]] = r;
    i = j;
  }
  return ranks;
}

RankTest RankSumTest(std::span<const double> a, std::span<const double> b) {
  std::vector<double> all(a.begin(), a.end());
  all.insert(all.end(), b.begin(), b.end());
  const std::vector<double> ranks = AverageRanks(all);
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size()), n = na + nb;
  double ra = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ra += ranks[i];
  RankTest t;
  t.n = static_cast<int>(a.size() + b.size());
  t.statistic = ra - na * (na + 1.0) / 2.0;
  std::sort(all.begin(), all.end());
  const double var = n > 1.0 ? na * nb / 12.0 * ((n + 1.0) - TieSum(all) / (n * (n - 1.0))) : 0.0;
  t.z = CorrectedZ(t.statistic, na * nb / 2.0, var);
  t.p = var > 0.0 ? TwoSidedP(t.z) : 1.0;
  return t;
}

RankTest SignedRankTest(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) throw std::invalid_argument("SignedRankTest: samples of different sizes");
  std::vector<double> d, mag;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a[i] - b[i];
    if (x != 0.0) {
      d.push_back(x);
      mag.push_back(std::abs(x));
    }
  }
  RankTest t;
  t.n = static_cast<int>(d.size());
  if (d.empty()) return t;
  const std::vector<double> ranks = AverageRanks(mag);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] > 0.0) t.statistic += ranks[i];
  }
  const double n = static_cast<double>(d.size());
  std::sort(mag.begin(), mag.end());
  const double var = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - TieSum(mag) / 48.0;
  t.z = CorrectedZ(t.statistic, n * (n + 1.0) / 4.0, var);
  t.p = var > 0.0 ? TwoSidedP(t.z) : 1.0;
  return t;
}

std::vector<std::int64_t> LogCheckpoints(std::int64_t budget, int n) {
  std::vector<std::int64_t> c;
  const double lb = std::log(static_cast<double>(budget));
  for (int k = 0; k < n; ++k) {
    const double e = n > 1 ? std::exp(lb * k / (n - 1)) : static_cast<double>(budget);
    const std::int64_t v = std::clamp<std::int64_t>(std::llround(e), 1, budget);
    if (c.empty() || v > c.back()) c.push_back(v);
  }
  if (c.back() != budget) c.push_back(budget);
  return c;
}

OptbenchResult RunOptbench(const OptbenchOptions& options) {
  ValidateOrThrow(options, "optbench");
  const double t0 = NowS();
  OptbenchResult r;
  r.options = options;
  r.options.progress = nullptr;
  r.options.cancel = nullptr;
  const std::size_t nf = options.functions.size(), nd = options.dims.size(), na = options.algorithms.size();
  const std::size_t ns = static_cast<std::size_t>(options.seeds);
  for (const auto& f : options.functions) {
    for (int d : options.dims) r.problems.push_back(MakeBenchmark(f, d));
  }
  for (int d : options.dims) {
    r.budgets.push_back(options.budget_per_dim * d);
    r.checkpoints.push_back(LogCheckpoints(r.budgets.back(), options.checkpoints));
  }

  // Runs, ordered by (function, dim, algorithm, seed); taken largest dimension first so
  // that the last runs on the pool are short.
  r.runs.resize(nf * nd * na * ns);
  std::vector<std::size_t> order(r.runs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto dim_of = [&](std::size_t i) { return options.dims[(i / (na * ns)) % nd]; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dim_of(a) > dim_of(b); });
  std::mutex progress_mutex;
  std::size_t done = 0;
  ThreadPool pool(options.threads);
  pool.ForEach(order.size(), [&](std::size_t k) {
    const std::size_t i = order[k];
    if (options.cancel != nullptr && options.cancel->load()) throw InterruptedError("interrupted: optbench stopped");
    OptbenchRun& run = r.runs[i];
    run.seed = i % ns + 1;
    run.algorithm = (i / ns) % na;
    run.dim = (i / (ns * na)) % nd;
    run.function = i / (ns * na * nd);
    const BenchmarkProblem& p = r.Problem(run.function, run.dim);
    const OptimizeResult o = RunAlgorithm(options.algorithms[run.algorithm], p.objective, p.box, r.budgets[run.dim], run.seed,
                                          options.cancel);
    run.best_f = o.best_f;
    run.error = FloorError(o.best_f - p.f_star);
    run.wall_s = o.wall_s;
    for (std::int64_t c : r.checkpoints[run.dim]) run.curve.push_back(FloorError(o.history[static_cast<std::size_t>(c - 1)] - p.f_star));
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++done, order.size());
    }
  });
  if (options.cancel != nullptr && options.cancel->load()) throw InterruptedError("interrupted: optbench stopped");
  for (auto& p : r.problems) p.objective = nullptr;

  // Cells and ranks.
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t d = 0; d < nd; ++d) {
      std::vector<double> medians;
      for (std::size_t a = 0; a < na; ++a) {
        OptbenchCell cell;
        cell.function = f;
        cell.dim = d;
        cell.algorithm = a;
        const std::size_t first = ((f * nd + d) * na + a) * ns;
        std::vector<double> errors;
        for (std::size_t s = 0; s < ns; ++s) {
          errors.push_back(r.runs[first + s].error);
          cell.cpu_s += r.runs[first + s].wall_s;
        }
        cell.error = Summarise(errors);
        for (std::size_t c = 0; c < r.checkpoints[d].size(); ++c) {
          std::vector<double> at;
          for (std::size_t s = 0; s < ns; ++s) at.push_back(r.runs[first + s].curve[c]);
          const Summary sc = Summarise(at);
          cell.median_curve.push_back(sc.median);
          cell.q1_curve.push_back(sc.q1);
          cell.q3_curve.push_back(sc.q3);
        }
        medians.push_back(cell.error.median);
        r.cells.push_back(std::move(cell));
      }
      const std::vector<double> ranks = AverageRanks(medians);
      for (std::size_t a = 0; a < na; ++a) r.cells[(f * nd + d) * na + a].rank = ranks[a];
    }
  }
  r.mean_rank.assign(nd, std::vector<double>(na, 0.0));
  r.overall_mean_rank.assign(na, 0.0);
  for (const auto& c : r.cells) {
    r.mean_rank[c.dim][c.algorithm] += c.rank / static_cast<double>(nf);
    r.overall_mean_rank[c.algorithm] += c.rank / static_cast<double>(nf * nd);
  }

  // IAO against AO.
  const auto iao = std::find(options.algorithms.begin(), options.algorithms.end(), "IAO");
  const auto ao = std::find(options.algorithms.begin(), options.algorithms.end(), "AO");
  if (iao != options.algorithms.end() && ao != options.algorithms.end()) {
    const std::size_t ai = static_cast<std::size_t>(iao - options.algorithms.begin());
    const std::size_t aa = static_cast<std::size_t>(ao - options.algorithms.begin());
    for (std::size_t f = 0; f < nf; ++f) {
      for (std::size_t d = 0; d < nd; ++d) {
        std::vector<double> ei, ea;
        for (std::size_t s = 0; s < ns; ++s) {
          ei.push_back(r.runs[((f * nd + d) * na + ai) * ns + s].error);
          ea.push_back(r.runs[((f * nd + d) * na + aa) * ns + s].error);
        }
        IaoVsAo v;
        v.function = f;
        v.dim = d;
        v.median_iao = r.Cell(f, d, ai).error.median;
        v.median_ao = r.Cell(f, d, aa).error.median;
        v.rank_sum = RankSumTest(ei, ea);
        v.signed_rank = SignedRankTest(ei, ea);
        v.outcome = v.rank_sum.p < 0.05 ? (v.rank_sum.z < 0.0 ? 1 : -1) : 0;
        r.iao_vs_ao.push_back(v);
      }
    }
  }
  r.wall_s = NowS() - t0;
  return r;
}

}  // namespace tricert::optimize
