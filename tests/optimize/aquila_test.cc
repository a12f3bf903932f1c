// optimize/aquila.h: the formulas of doc 03 and the paper's s5.2 (the Chebyshev map, the
// lens-imaging opposite, the Levy constant), the budget and the history, bit-identical
// results on 1 and 2 threads, and what the IAO reaches on a shifted sphere and a shifted
// Rastrigin within a budget (thresholds measured, with a margin; see each test).

#include "optimize/aquila.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "common/errors.h"

namespace tricert::optimize {
namespace {

// The optimum of the test functions at a point away from the origin and the box centre.
std::vector<double> Shift(int dim) {
  std::vector<double> o(static_cast<std::size_t>(dim));
  for (int d = 0; d < dim; ++d) o[d] = 37.0 - 7.3 * d;  // 37, 29.7, ..., -28.7: inside [-100, 100]
  return o;
}
StopRule Budget(std::int64_t n) {
  StopRule s;
  s.budget = n;
  return s;
}
StopRule WithTarget(StopRule s, double target) {
  s.target = target;
  return s;
}
StopRule WithTimeLimit(StopRule s, double seconds) {
  s.time_limit_s = seconds;
  return s;
}
Box Cube(int dim, double half) {
  return Box{std::vector<double>(static_cast<std::size_t>(dim), -half), std::vector<double>(static_cast<std::size_t>(dim), half)};
}
double ShiftedSphere(std::span<const double> x) {
  const auto o = Shift(static_cast<int>(x.size()));
  double s = 0.0;
  for (std::size_t d = 0; d < x.size(); ++d) s += (x[d] - o[d]) * (x[d] - o[d]);
  return s;
}
double ShiftedRastrigin(std::span<const double> x) {  // box [-5.12, 5.12], shift scaled into it
  double s = 10.0 * static_cast<double>(x.size());
  const auto o = Shift(static_cast<int>(x.size()));
  for (std::size_t d = 0; d < x.size(); ++d) {
    const double z = x[d] - o[d] * 0.04;
    s += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
  }
  return s;
}

TEST(Chebyshev, IsTheCubicMapAndStaysInTheInterval) {
  for (double m : {-0.9, -0.3, 0.1, 0.77}) EXPECT_DOUBLE_EQ(ChebyshevT3(m), 4 * m * m * m - 3 * m);
  EXPECT_DOUBLE_EQ(ChebyshevT3(std::cos(0.4)), std::cos(1.2));  // T3(cos t) = cos 3t
  double m = 0.123456789;
  for (int k = 0; k < 100000; ++k) {
    m = ChebyshevT3(m);
    ASSERT_TRUE(m >= -1.0 && m <= 1.0) << k;
  }
  // the fixed points and the points that fall on them are traps; generic points are not
  for (double p : {0.0, 1.0, -1.0, 0.5, -0.5, std::sqrt(3.0) / 2.0, -std::sqrt(3.0) / 2.0, 1.5}) EXPECT_TRUE(NearChebyshevTrap(p)) << p;
  EXPECT_FALSE(NearChebyshevTrap(0.3));
  EXPECT_DOUBLE_EQ(ChebyshevT3(0.5), -1.0);
  EXPECT_DOUBLE_EQ(ChebyshevT3(-1.0), -1.0);
}

TEST(Chebyshev, ChaoticSequencesLeanToTheBoundsAsTheArcsineLaw) {
  // doc 03: the invariant density 1 / (pi sqrt(1 - m^2)) puts acos(0.8)/pi = 0.2048 of the
  // points above 0.8 (the outer 10 % of the range), against 0.1 for uniform points. Orbits of
  // a population's length (60) from spread starts, as the initialisation makes them.
  int outer = 0, total = 0;
  for (int start = 0; start < 4000; ++start) {
    double m = -0.999 + 1.998 * (start + 0.5) / 4000.0;
    if (NearChebyshevTrap(m)) continue;
    for (int k = 0; k < 60; ++k) {
      m = ChebyshevT3(m);
      if (k < 5) continue;  // a few steps to forget the uniform start
      outer += m > 0.8;
      ++total;
    }
  }
  EXPECT_NEAR(static_cast<double>(outer) / total, std::acos(0.8) / std::numbers::pi, 0.01);
}

TEST(LensOpposite, IsTheMirrorForKOneAndTheLensFormulaOtherwise) {
  EXPECT_DOUBLE_EQ(LensOpposite(2.0, 0.0, 10.0, 1.0), 8.0);
  EXPECT_DOUBLE_EQ(LensOpposite(-3.0, -5.0, 5.0, 1.0), 3.0);
  // k = 2: (a + b)/2 + (a + b)/4 - x/2 on [0, 10]: 5 + 2.5 - 1 = 6.5
  EXPECT_DOUBLE_EQ(LensOpposite(2.0, 0.0, 10.0, 2.0), 6.5);
  // clamped to the box: k = 0.5 on [0, 10] gives 5 + 10 - 2 x, = 15 at x = 0
  EXPECT_DOUBLE_EQ(LensOpposite(0.0, 0.0, 10.0, 0.5), 10.0);
}

TEST(Levy, SigmaIsDoc03sConstant) { EXPECT_NEAR(LevySigma(), 0.696575, 5e-7); }

TEST(Aquila, SpendsExactlyTheBudgetAndTheHistoryIsTheRunningBest) {
  for (auto init : {Initialisation::kRandom, Initialisation::kChaoticEliteOpposition}) {
    AquilaOptions o;
    o.init = init;
    o.population = 20;
    const OptimizeResult r = Aquila(ShiftedSphere, Cube(5, 100.0), Budget(1234), o);
    EXPECT_EQ(r.evaluations, 1234);
    ASSERT_EQ(r.history.size(), 1234u);
    EXPECT_TRUE(std::is_sorted(r.history.rbegin(), r.history.rend()));  // non-increasing
    EXPECT_EQ(r.history.back(), r.best_f);
    EXPECT_EQ(ShiftedSphere(r.best_x), r.best_f);
    EXPECT_EQ(r.stop, StopReason::kBudget);
    EXPECT_EQ(r.algorithm, init == Initialisation::kRandom ? "AO" : "IAO");
    for (double v : r.best_x) EXPECT_TRUE(v >= -100.0 && v <= 100.0);
  }
}

TEST(Aquila, TheImprovedInitialisationCountsItsThreePopulations) {
  // 3 N evaluations before the first iteration: with budget 3 N the search is the elite
  // selection alone, and it is at least as good as the random population (its first third).
  AquilaOptions o;
  o.population = 10;
  const OptimizeResult iao = Aquila(ShiftedSphere, Cube(4, 100.0), Budget(30), o);
  EXPECT_EQ(iao.evaluations, 30);
  EXPECT_LE(iao.history[29], iao.history[9]);
  o.init = Initialisation::kRandom;
  const OptimizeResult ao = Aquila(ShiftedSphere, Cube(4, 100.0), Budget(10), o);
  EXPECT_EQ(ao.history, std::vector<double>(iao.history.begin(), iao.history.begin() + 10))
      << "AO's and IAO's random populations are the same points (one stream)";
}

TEST(Aquila, SameSeedSameResultOnOneAndTwoThreads) {
  for (auto init : {Initialisation::kRandom, Initialisation::kChaoticEliteOpposition}) {
    AquilaOptions o;
    o.init = init;
    o.seed = 77;
    o.threads = 1;
    const OptimizeResult one = Aquila(ShiftedRastrigin, Cube(6, 5.12), Budget(3000), o);
    o.threads = 2;
    const OptimizeResult two = Aquila(ShiftedRastrigin, Cube(6, 5.12), Budget(3000), o);
    EXPECT_EQ(one.best_x, two.best_x);
    EXPECT_EQ(one.history, two.history);  // bit for bit
    o.seed = 78;
    const OptimizeResult other = Aquila(ShiftedRastrigin, Cube(6, 5.12), Budget(3000), o);
    EXPECT_NE(one.best_x, other.best_x);
  }
  const OptimizeResult r1 = RandomSearch(ShiftedSphere, Cube(3, 100.0), Budget(500), 5, 1);
  const OptimizeResult r2 = RandomSearch(ShiftedSphere, Cube(3, 100.0), Budget(500), 5, 2);
  EXPECT_EQ(r1.history, r2.history);
}

TEST(Aquila, StopsOnTheTargetAndOnTheTimeLimit) {
  AquilaOptions o;
  const OptimizeResult r = Aquila(ShiftedSphere, Cube(3, 100.0), WithTarget(Budget(100000), 1.0), o);
  EXPECT_EQ(r.stop, StopReason::kTarget);
  ASSERT_TRUE(r.evaluations_to_target.has_value());
  EXPECT_LE(r.history[*r.evaluations_to_target - 1], 1.0);
  EXPECT_GT(r.history[*r.evaluations_to_target - 2], 1.0);
  EXPECT_LT(r.evaluations, 100000);
  const auto slow = [](std::span<const double> x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return ShiftedSphere(x);
  };
  const OptimizeResult t = Aquila(slow, Cube(3, 100.0), WithTimeLimit(Budget(100000), 0.2), o);
  EXPECT_EQ(t.stop, StopReason::kTimeLimit);
  EXPECT_LT(t.evaluations, 1000);
}

TEST(Aquila, NaNIsWorseThanAnyNumber) {
  const auto f = [](std::span<const double> x) { return x[0] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : -x[0]; };
  const OptimizeResult r = Aquila(f, Cube(2, 1.0), Budget(600), AquilaOptions{});
  EXPECT_LE(r.best_x[0], 0.0);
  EXPECT_FALSE(std::isnan(r.best_f));
}

TEST(Aquila, BadOptionsAreConfigErrors) {
  AquilaOptions o;
  o.population = 2;
  EXPECT_THROW(Aquila(ShiftedSphere, Cube(2, 1.0), StopRule{}, o), ConfigError);
  EXPECT_THROW(Aquila(ShiftedSphere, Cube(2, 1.0), Budget(0), AquilaOptions{}), ConfigError);
  Box bad = Cube(2, 1.0);
  bad.upper[1] = -2.0;
  try {
    Aquila(ShiftedSphere, bad, StopRule{}, AquilaOptions{});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("box.upper[1] = -2"), std::string::npos) << e.what();
  }
}

// Thresholds: the medians over 11 seeds measured when written (IAO, N = 30), with the
// threshold a factor above the worst seed; random search's median shows the search is real.
double MedianOver(int seeds, const std::function<double(std::uint64_t)>& run) {
  std::vector<double> v;
  for (int s = 1; s <= seeds; ++s) v.push_back(run(static_cast<std::uint64_t>(s)));
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Aquila, ReachesTheThresholdsOnShiftedFunctions) {
  const StopRule stop = Budget(10000);
  const auto iao = [&](const Objective& f, const Box& b) {
    return [&, f, b](std::uint64_t seed) {
      AquilaOptions o;
      o.seed = seed;
      return Aquila(f, b, stop, o).best_f;
    };
  };
  const auto random = [&](const Objective& f, const Box& b) {
    return [&, f, b](std::uint64_t seed) { return RandomSearch(f, b, stop, seed, 1).best_f; };
  };
  const double sphere = MedianOver(11, iao(ShiftedSphere, Cube(10, 100.0)));
  const double sphere_random = MedianOver(11, random(ShiftedSphere, Cube(10, 100.0)));
  const double rastrigin = MedianOver(11, iao(ShiftedRastrigin, Cube(10, 5.12)));
  const double rastrigin_random = MedianOver(11, random(ShiftedRastrigin, Cube(10, 5.12)));
  std::printf("median best, 10-D, 10000 evaluations: sphere IAO %.4g random %.4g; rastrigin IAO %.4g random %.4g\n",
              sphere, sphere_random, rastrigin, rastrigin_random);
  // Measured: sphere 808.6 (random 4878), Rastrigin 32.58 (random 68.85). The thresholds
  // leave a factor 2.5 and 1.5; the paper's AO equations pull towards the origin (doc 03),
  // so on a shifted sphere they are far from 0: that is the finding, not a test artefact.
  EXPECT_LT(sphere, 2000.0);
  EXPECT_LT(rastrigin, 50.0);
  EXPECT_LT(sphere, 0.5 * sphere_random);
  EXPECT_LT(rastrigin, 0.75 * rastrigin_random);
}

}  // namespace
}  // namespace tricert::optimize
