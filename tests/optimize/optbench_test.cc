// The benchmark suite (optimize/optbench.h): its statistics on hand-computed examples, its
// options' validation, and a small suite run that does not depend on the threads.
#include "optimize/optbench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/errors.h"
#include "optimize/benchmark_functions.h"
#include "tests/common/compare.h"

namespace tricert::optimize {
namespace {

using tricert::testing::CompareNear;

TEST(OptbenchStatistics, QuantilesInterpolateBetweenOrderStatistics) {
  // GIVEN 4, 1, 3, 2 (sorted 1 2 3 4): type 7, h = 3 p
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  const std::vector<double> odd = {5, 0, 10};
  const Summary s = Summarise(odd);
  EXPECT_DOUBLE_EQ(s.median, 5.0);
  EXPECT_DOUBLE_EQ(s.q1, 2.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.5);
  EXPECT_DOUBLE_EQ(s.min, 0.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.25), 7.0);
  EXPECT_THROW(Quantile({}, 0.5), std::invalid_argument);
}

TEST(OptbenchStatistics, TiedValuesShareTheirAverageRank) {
  const std::vector<double> v = {10, 20, 10, 30, 20, 20};
  // 10, 10 -> ranks 1, 2 -> 1.5; 20 x 3 -> 3, 4, 5 -> 4; 30 -> 6
  EXPECT_EQ(AverageRanks(v), (std::vector<double>{1.5, 4, 1.5, 6, 4, 4}));
  EXPECT_EQ(AverageRanks(std::vector<double>{0, 0, 0}), (std::vector<double>{2, 2, 2}));
}

TEST(OptbenchStatistics, RankSumTestMatchesTheHandComputedNormalApproximation) {
  // GIVEN a = 1 2 3, b = 4 5 6: U = 0, mean 4.5, var 3 3 7 / 12 = 5.25,
  // z = (0 - 4.5 + 0.5) / sqrt(5.25) = -1.74574, p = erfc(1.74574 / sqrt 2) = 0.0808556
  const RankTest t = RankSumTest(std::vector<double>{1, 2, 3}, std::vector<double>{4, 5, 6});
  EXPECT_DOUBLE_EQ(t.statistic, 0.0);
  EXPECT_TRUE(CompareNear(t.z, -1.7457431218879391, 1e-12, 0));
  EXPECT_TRUE(CompareNear(t.p, 0.0808555983700523, 1e-12, 0));
  // b below a: the same p, z positive
  const RankTest r = RankSumTest(std::vector<double>{4, 5, 6}, std::vector<double>{1, 2, 3});
  EXPECT_DOUBLE_EQ(r.statistic, 9.0);
  EXPECT_TRUE(CompareNear(r.z, 1.7457431218879391, 1e-12, 0));
  // GIVEN ties: a = 1 2 2, b = 2 3 4: ranks 1, 3, 3 | 3, 5, 6; U = 7 - 6 = 1; one tie group
  // of 3: var = 9/12 (7 - 24 / 30) = 4.65; z = (1 - 4.5 + 0.5) / sqrt(4.65) = -1.39122
  const RankTest u = RankSumTest(std::vector<double>{1, 2, 2}, std::vector<double>{2, 3, 4});
  EXPECT_DOUBLE_EQ(u.statistic, 1.0);
  EXPECT_TRUE(CompareNear(u.z, -1.3912166872805047, 1e-12, 0));
  EXPECT_TRUE(CompareNear(u.p, 0.16415972847851523, 1e-12, 0));
  // All equal: no evidence, p = 1
  EXPECT_EQ(RankSumTest(std::vector<double>{0, 0, 0}, std::vector<double>{0, 0}).p, 1.0);
}

TEST(OptbenchStatistics, SignedRankTestMatchesTheHandComputedNormalApproximation) {
  // GIVEN differences 1 2 3 4 5: W+ = 15, n = 5, mean 7.5, var 5 6 11 / 24 = 13.75,
  // z = (15 - 7.5 - 0.5) / sqrt(13.75) = 1.88776, p = 0.0590582
  const RankTest t = SignedRankTest(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>(5, 0.0));
  EXPECT_DOUBLE_EQ(t.statistic, 15.0);
  EXPECT_EQ(t.n, 5);
  EXPECT_TRUE(CompareNear(t.z, 1.8877596148970779, 1e-12, 0));
  EXPECT_TRUE(CompareNear(t.p, 0.05905822909053674, 1e-12, 0));
  // GIVEN differences 1 2 -2 0 5: the 0 dropped; |d| 1 2 2 5 -> ranks 1 2.5 2.5 4;
  // W+ = 7.5, n = 4, mean 5, var 4 5 9 / 24 - (8 - 2) / 48 = 7.375, z = 2 / sqrt(7.375)
  const RankTest u = SignedRankTest(std::vector<double>{1, 2, 2, 0, 5}, std::vector<double>{0, 0, 4, 0, 0});
  EXPECT_DOUBLE_EQ(u.statistic, 7.5);
  EXPECT_EQ(u.n, 4);
  EXPECT_TRUE(CompareNear(u.z, 0.7364596943186588, 1e-12, 0));
  EXPECT_TRUE(CompareNear(u.p, 0.4614509878333608, 1e-12, 0));
  EXPECT_EQ(SignedRankTest(std::vector<double>{1, 2}, std::vector<double>{1, 2}).p, 1.0);
}

TEST(OptbenchStatistics, CheckpointsAreLogSpacedFromOneToTheBudget) {
  const std::vector<std::int64_t> c = LogCheckpoints(10000, 50);
  ASSERT_GE(c.size(), 35u);
  EXPECT_LE(c.size(), 50u);
  EXPECT_EQ(c.front(), 1);
  EXPECT_EQ(c.back(), 10000);
  EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
  EXPECT_EQ(std::adjacent_find(c.begin(), c.end()), c.end());
  // Log-spaced: the middle one near sqrt(10000)
  EXPECT_NEAR(std::log10(static_cast<double>(c[c.size() / 2])), 2.0, 0.3);
  EXPECT_EQ(LogCheckpoints(1, 50), (std::vector<std::int64_t>{1}));
}

TEST(Optbench, NoFunctionOfTheDefaultSuiteHasALocalOptimumAtTheBoxCentre) {
  // doc 03: an optimiser pulled towards the origin must not win by it. At the centre of
  // every default function's box some coordinate step of 1e-3 of the box descends.
  for (const auto& name : DefaultOptbenchFunctions()) {
    for (int dim : {10, 30}) {
      const BenchmarkProblem p = MakeBenchmark(name, dim);
      std::vector<double> centre(static_cast<std::size_t>(dim));
      for (int d = 0; d < dim; ++d) centre[d] = (p.box.lower[d] + p.box.upper[d]) / 2.0;
      const double f0 = p.objective(centre);
      bool descends = false;
      for (int d = 0; d < dim && !descends; ++d) {
        for (double s : {-1.0, 1.0}) {
          std::vector<double> y = centre;
          y[d] += s * 1e-3 * (p.box.upper[d] - p.box.lower[d]);
          descends = descends || p.objective(y) < f0;
        }
      }
      EXPECT_TRUE(descends) << name << " D=" << dim;
      EXPECT_GT(f0 - p.f_star, 1.0) << name << " D=" << dim;
    }
  }
  EXPECT_EQ(DefaultOptbenchFunctions().size(), 26u);
}

TEST(Optbench, OptionsAreCheckedNamingTheField) {
  OptbenchOptions o = QuickOptbenchOptions();
  EXPECT_NO_THROW(ValidateOrThrow(o, "optbench"));
  const auto message = [](const OptbenchOptions& bad) -> std::string {
    try {
      ValidateOrThrow(bad, "optbench");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  OptbenchOptions bad = o;
  bad.seeds = 0;
  EXPECT_NE(message(bad).find("optbench.seeds = 0: expected an integer in [1, 1000]"), std::string::npos) << message(bad);
  bad = o;
  bad.functions = {"sphere", "nope"};
  EXPECT_NE(message(bad).find("optbench.functions = \"nope\": expected one of sphere, elliptic"), std::string::npos) << message(bad);
  bad = o;
  bad.algorithms = {"IAO", "XX"};
  EXPECT_NE(message(bad).find("\"XX\": expected one of IAO, AO, random, DE, SADE, PSO, CMA-ES, ABC, GWO"), std::string::npos);
  bad = o;
  bad.dims = {7};
  EXPECT_NE(message(bad).find("optbench.dims = 7"), std::string::npos);
  bad = o;
  bad.dims = {2};
  bad.functions = {"cec14_f17"};
  EXPECT_NE(message(bad).find("optbench.dims = 2"), std::string::npos);
  bad = o;
  bad.functions = {"sphere", "sphere"};
  EXPECT_NE(message(bad).find("each name once"), std::string::npos);
  bad = o;
  bad.budget_per_dim = 0;
  EXPECT_NE(message(bad).find("budget_per_dim = 0"), std::string::npos);
}

TEST(Optbench, ASmallSuiteIsTheSameWhateverTheThreadsAndItsStatisticsAreTheRuns) {
  // GIVEN two functions at D = 2 and 10, three algorithms, 4 seeds
  OptbenchOptions o;
  o.functions = {"sphere", "cec14_f1"};
  o.dims = {2, 10};
  o.algorithms = {"IAO", "AO", "random"};
  o.seeds = 4;
  o.budget_per_dim = 60;
  o.checkpoints = 10;
  o.threads = 1;
  std::size_t calls = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 48u);
    EXPECT_LE(done, total);
  };
  const OptbenchResult a = RunOptbench(o);
  EXPECT_EQ(calls, 48u);
  o.threads = 2;
  o.progress = nullptr;
  const OptbenchResult b = RunOptbench(o);
  // THEN every run is the same (by index) with 1 and 2 threads
  ASSERT_EQ(a.runs.size(), 48u);
  ASSERT_EQ(b.runs.size(), 48u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].best_f, b.runs[i].best_f) << i;
    EXPECT_EQ(a.runs[i].curve, b.runs[i].curve) << i;
    EXPECT_EQ(a.runs[i].seed, i % 4 + 1);
  }
  EXPECT_EQ(a.budgets, (std::vector<std::int64_t>{120, 600}));
  // AND each cell's statistics are those of its runs; ranks are of the medians
  ASSERT_EQ(a.cells.size(), 12u);
  for (std::size_t f = 0; f < 2; ++f) {
    for (std::size_t d = 0; d < 2; ++d) {
      std::vector<double> medians;
      for (std::size_t al = 0; al < 3; ++al) {
        const OptbenchCell& c = a.Cell(f, d, al);
        std::vector<double> e;
        for (const auto& run : a.runs) {
          if (run.function == f && run.dim == d && run.algorithm == al) {
            e.push_back(run.error);
            EXPECT_EQ(run.curve.back(), run.error);  // the curve ends at the final error
            EXPECT_GE(run.error, 0.0);
          }
        }
        ASSERT_EQ(e.size(), 4u);
        EXPECT_EQ(c.error.median, Quantile(e, 0.5));
        EXPECT_EQ(c.error.q1, Quantile(e, 0.25));
        EXPECT_EQ(c.error.q3, Quantile(e, 0.75));
        medians.push_back(c.error.median);
      }
      const std::vector<double> ranks = AverageRanks(medians);
      for (std::size_t al = 0; al < 3; ++al) EXPECT_EQ(a.Cell(f, d, al).rank, ranks[al]);
    }
  }
  // AND the mean ranks are the ranks' means (they sum to 1 + 2 + 3 per dimension)
  for (std::size_t d = 0; d < 2; ++d) {
    EXPECT_DOUBLE_EQ(a.mean_rank[d][0] + a.mean_rank[d][1] + a.mean_rank[d][2], 6.0);
    EXPECT_DOUBLE_EQ(a.mean_rank[d][0], (a.Cell(0, d, 0).rank + a.Cell(1, d, 0).rank) / 2.0);
  }
  EXPECT_DOUBLE_EQ(a.overall_mean_rank[2], (a.mean_rank[0][2] + a.mean_rank[1][2]) / 2.0);
  // AND IAO against AO is tested per (function, dim)
  ASSERT_EQ(a.iao_vs_ao.size(), 4u);
  for (const auto& v : a.iao_vs_ao) {
    EXPECT_GE(v.rank_sum.p, 0.0);
    EXPECT_LE(v.rank_sum.p, 1.0);
    EXPECT_EQ(v.outcome, v.rank_sum.p < 0.05 ? (v.rank_sum.z < 0 ? 1 : -1) : 0);
  }
}

TEST(Optbench, ErrorsBelowTheFloorCountAsZero) {
  // CMA-ES solves the 2-D sphere far below 1e-8 in 2000 evaluations
  OptbenchOptions o;
  o.functions = {"sphere"};
  o.dims = {2};
  o.algorithms = {"CMA-ES"};
  o.seeds = 3;
  o.budget_per_dim = 1000;
  const OptbenchResult r = RunOptbench(o);
  for (const auto& run : r.runs) {
    EXPECT_LT(run.best_f, kErrorFloor);
    EXPECT_EQ(run.error, 0.0);
  }
  EXPECT_TRUE(r.iao_vs_ao.empty());
  EXPECT_EQ(r.cells[0].rank, 1.0);
}

}  // namespace
}  // namespace tricert::optimize
