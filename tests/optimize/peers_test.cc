// Every algorithm of the benchmark (optimize/peers.h) behind RunAlgorithm: exactly the
// budget, evaluations past it never counted, the same seed the same result, and each one
// measurably solving a 10-D shifted rotated sphere.
#include "optimize/peers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "common/errors.h"
#include "optimize/benchmark_functions.h"

namespace tricert::optimize {
namespace {

/// The objective with every value it returned, in call order (the runs are single threaded).
struct Recorded {
  std::shared_ptr<std::vector<double>> values = std::make_shared<std::vector<double>>();
  Objective Wrap(Objective f) const {
    return [f, v = values](std::span<const double> x) {
      const double y = f(x);
      v->push_back(y);
      return y;
    };
  }
};

TEST(Peers, EveryAlgorithmSpendsExactlyTheBudgetAndCountsNothingPastIt) {
  const BenchmarkProblem p = MakeBenchmark("rastrigin", 10);
  // A budget that no population divides: the last generation is partial for everyone.
  for (std::int64_t budget : {1003, 17}) {
    for (const auto& name : AlgorithmNames()) {
      // GIVEN the objective recorded
      const Recorded rec;
      // WHEN the algorithm runs with the budget
      const OptimizeResult r = RunAlgorithm(name, rec.Wrap(p.objective), p.box, budget, 3);
      // THEN its history has one entry per evaluation of the budget, non-increasing
      EXPECT_EQ(r.algorithm, name);
      ASSERT_EQ(r.history.size(), static_cast<std::size_t>(budget)) << name;
      EXPECT_EQ(r.evaluations, budget) << name;
      EXPECT_TRUE(std::is_sorted(r.history.rbegin(), r.history.rend())) << name;
      EXPECT_EQ(r.history.back(), r.best_f) << name;
      // AND it evaluated at least the budget, at most one generation more (pagmo's last one)
      const auto made = static_cast<std::int64_t>(rec.values->size());
      const std::int64_t np = AlgorithmPopulation(name, 10);
      EXPECT_GE(made, budget) << name;
      EXPECT_LT(made, std::max(budget, np) + 2 * np) << name;
      // AND its best is the best of the first `budget` evaluations, not of any later one
      const double first = *std::min_element(rec.values->begin(), rec.values->begin() + budget);
      EXPECT_EQ(r.best_f, first) << name;
      for (std::int64_t k = 0; k < budget; ++k) {
        const double best = *std::min_element(rec.values->begin(), rec.values->begin() + k + 1);
        ASSERT_EQ(r.history[static_cast<std::size_t>(k)], best) << name << " evaluation " << k + 1;
      }
      ASSERT_EQ(r.best_x.size(), 10u);
      EXPECT_EQ(p.objective(r.best_x), r.best_f) << name;
    }
  }
}

TEST(Peers, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  const BenchmarkProblem p = MakeBenchmark("cec14_f4", 10);
  for (const auto& name : AlgorithmNames()) {
    const OptimizeResult a = RunAlgorithm(name, p.objective, p.box, 2000, 11);
    const OptimizeResult b = RunAlgorithm(name, p.objective, p.box, 2000, 11);
    const OptimizeResult c = RunAlgorithm(name, p.objective, p.box, 2000, 12);
    EXPECT_EQ(a.history, b.history) << name;
    EXPECT_EQ(a.best_x, b.best_x) << name;
    EXPECT_NE(a.history, c.history) << name;
  }
}

TEST(Peers, EachAlgorithmGetsBelowItsMeasuredErrorOnTheShiftedSphere) {
  // GIVEN the 10-D shifted rotated sphere (box [-100, 100]^10, f* = 0) and 10000 evaluations
  // THEN the median error over seeds 1..5 is below each algorithm's threshold. Measured
  // medians (this commit): CMA-ES 6.8e-28, SADE 8.8e-11, PSO 1.1e-8, DE 2.0e-3, ABC 4.2e-3,
  // GWO 10, IAO 1.65e3, random 4.4e3, AO 7.8e3; the best of the 30 initial random points is
  // 2.3e4. Thresholds: about 100x the measured median where it converges (50x for DE, ABC,
  // 20x for GWO), 2x for IAO (still below random search) and for AO (still below its initial
  // population: the paper's equations do not solve the shifted sphere, doc 03 measured 3.2e3).
  // A broken wrapper, a wrong seed or a budget spent elsewhere fails this.
  const BenchmarkProblem p = MakeBenchmark("sphere", 10);
  const struct {
    const char* name;
    double threshold;
  } cases[] = {
      {"CMA-ES", 1e-25}, {"SADE", 1e-8}, {"PSO", 1e-6}, {"DE", 0.1}, {"ABC", 0.2},
      {"GWO", 200}, {"IAO", 3.3e3}, {"AO", 1.5e4}, {"random", 1e4},
  };
  for (const auto& c : cases) {
    std::vector<double> errors;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) errors.push_back(RunAlgorithm(c.name, p.objective, p.box, 10000, seed).best_f);
    std::sort(errors.begin(), errors.end());
    EXPECT_LT(errors[2], c.threshold) << c.name << ": median error " << errors[2];
    if (std::string(c.name) == "random") {
      EXPECT_GT(errors[2], 1e3) << "random search cannot solve it in 10000 points";
    }
  }
}

TEST(Peers, RefusesUnknownNamesListingThemAndABadBudget) {
  const BenchmarkProblem p = MakeBenchmark("sphere", 2);
  try {
    RunAlgorithm("NSGA", p.objective, p.box, 100, 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"NSGA\""), std::string::npos) << m;
    EXPECT_NE(m.find("CMA-ES"), std::string::npos) << m;
    EXPECT_NE(m.find("GWO"), std::string::npos) << m;
  }
  EXPECT_THROW(RunAlgorithm("DE", p.objective, p.box, 0, 1), ConfigError);
  EXPECT_EQ(AlgorithmPopulation("CMA-ES", 10), 10);
  EXPECT_EQ(AlgorithmPopulation("CMA-ES", 30), 14);
  EXPECT_EQ(AlgorithmPopulation("ABC", 30), 30);
}

TEST(Peers, CancelStopsARunWithInterruptedError) {
  const BenchmarkProblem p = MakeBenchmark("sphere", 10);
  std::atomic<bool> cancel{true};
  for (const auto& name : AlgorithmNames()) {
    EXPECT_THROW(RunAlgorithm(name, p.objective, p.box, 5000, 1, &cancel), InterruptedError) << name;
  }
}

}  // namespace
}  // namespace tricert::optimize
