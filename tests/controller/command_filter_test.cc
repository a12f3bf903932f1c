// Tests of controller/command_filter.h: the second-order attitude command filter
// q'' = wn^2 (r - q) - 2 zeta wn q' (doc 01 s4).

#include "controller/command_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/common/compare.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

TEST(CommandFilterTest, DerivativeIsTheSecondOrderLaw) {
  // GIVEN wn = 20 rad/s, zeta = 0.7 and a state off the reference
  const CommandFilter<double> f(20.0, 0.7);
  // WHEN the derivative is taken
  const auto d = f.CalcDerivative({0.1, -0.5}, 0.3);
  // THEN (q', q'') = (q', 400 (r - q) - 28 q') (a few roundings of ~100: 4 eps of 100)
  EXPECT_EQ(d.q, -0.5);
  EXPECT_TRUE(CompareNear(d.q_dot, 400.0 * 0.2 + 28.0 * 0.5, 0.0, Tolerance<double>::Rel(4) * 100.0));
}

TEST(CommandFilterTest, TracksAStepWithCriticalDamping) {
  // GIVEN the doc 01 s7 filter (wn = 20, zeta = 1) at rest at 0, and a unit step reference
  const CommandFilter<double> f(20.0, 1.0);
  CommandFilterState<double> s;
  // WHEN integrated by RK4 with h = 1e-4 s for 0.25 s
  const double h = 1e-4;
  auto add = [](CommandFilterState<double> a, double k, CommandFilterState<double> b) {
    return CommandFilterState<double>{a.q + k * b.q, a.q_dot + k * b.q_dot};
  };
  bool overshoot = false;
  for (int n = 0; n < 2500; ++n) {
    const auto k1 = f.CalcDerivative(s, 1.0);
    const auto k2 = f.CalcDerivative(add(s, h / 2, k1), 1.0);
    const auto k3 = f.CalcDerivative(add(s, h / 2, k2), 1.0);
    const auto k4 = f.CalcDerivative(add(s, h, k3), 1.0);
    s.q += h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    s.q_dot += h / 6 * (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot);
    overshoot = overshoot || s.q > 1.0;
  }
  // THEN it matches the critically damped solution q = 1 - (1 + wn t) exp(-wn t) at
  // t = 0.25 (RK4 error ~ (wn h)^4 = 2e-11 relative over the run: allow 1e-9), without
  // overshoot
  const double t = 0.25, wn = 20.0;
  EXPECT_TRUE(CompareNear(s.q, 1.0 - (1.0 + wn * t) * std::exp(-wn * t), 0.0, 1e-9));
  EXPECT_TRUE(CompareNear(s.q_dot, wn * wn * t * std::exp(-wn * t), 0.0, 1e-9 * wn));
  EXPECT_FALSE(overshoot);
}

TEST(CommandFilterTest, FloatFilterMatchesDouble) {
  // GIVEN the same filter in float and double WHEN evaluated on the same float inputs
  const CommandFilter<float> ff(20.0, 1.0);
  const CommandFilter<double> fd(20.0, 1.0);
  const auto df = ff.CalcDerivative({0.25f, -1.5f}, 0.4f);
  const auto dd = fd.CalcDerivative({0.25, -1.5}, 0.4f);
  // THEN q'' agrees within the roundings of wn^2, 2 zeta wn, r - q, two products and the
  // difference (6 float eps of the terms' magnitudes 400 * 0.15 + 40 * 1.5 = 120)
  EXPECT_EQ(static_cast<double>(df.q), dd.q);
  EXPECT_TRUE(CompareNear(static_cast<double>(df.q_dot), dd.q_dot, 0.0, Tolerance<float>::Rel(6) * 120.0));
}

}  // namespace
}  // namespace tricert::controller
