// Tests of verify/envelope.h, the Lyapunov envelope monitor (doc 02 s1), on hand-made
// trajectories whose V, B and observed bounds are known in closed form, and on the paper's
// Case 1.

#include "verify/envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tests/common/compare.h"
#include "verify/lyapunov.h"
#include "sim/simulate.h"
#include "verify/check_flight.h"

namespace tricert::verify {
namespace {

using tricert::testing::CompareNear;
using Tol = tricert::testing::Tolerance<double>;

/// n instants 0, dt, ..., everything zero; gains with rho = 1 (c_a 2, c_b 1.5, l 2,
/// tau 0.2: the terms are 2, 1, 1, 2.25).
ChannelSeries Zero(int n, double dt, double kb = 0.5) {
  ChannelSeries s;
  s.gains = {2.0, 1.5, 2.0, 0.2};
  s.kb = kb;
  for (int k = 0; k < n; ++k) s.t.push_back(k * dt);
  s.e1.assign(n, 0.0);
  s.x2 = s.r_dot = s.d = s.d_hat = s.xc_dot = s.e1;
  return s;
}

TEST(EnvelopeTest, AConstantVFailsTheDecayingEnvelopeAtTheFirstStep) {
  // GIVEN a frozen trajectory: e1 = 0.1 with r' = 0, so alpha = -c_a e1 is constant, and
  // x2 = alpha (e2 = 0, a hand-made state: all of V is in the barrier term); no
  // disturbance: xi = r_d = 0, M = 0
  ChannelSeries s = Zero(101, 0.01);
  s.e1.assign(101, 0.1);
  s.x2.assign(101, -2.0 * 0.1);
  const double e2 = 0.0;
  // WHEN monitored
  const EnvelopeReport r = MonitorEnvelope(s);
  // THEN V(t) = V0, B = V0 e^(-t): the envelope fails at the first instant after 0
  EXPECT_EQ(r.analysis.rho, 1.0);
  EXPECT_EQ(r.xi_observed, 0.0);
  EXPECT_EQ(r.r_d_observed, 0.0);
  EXPECT_TRUE(CompareNear(r.v0, TangentBlfLyapunov(0.1, e2, 0.0, 0.0, 0.5), Tol::Rel(4), 0.0));
  EXPECT_FALSE(r.held);
  ASSERT_TRUE(r.first_failure_s.has_value());
  EXPECT_EQ(*r.first_failure_s, 0.01);
  EXPECT_TRUE(CompareNear(r.max_v_over_b, std::exp(1.0), Tol::Rel(16), 0.0));  // at t = 1
  // and the tangent bound of B falls below |e1| = 0.1 as B decays below V
  EXPECT_LT(r.min_bound_margin, 0.0);
  // the level max(V0, M/rho) is V0, whose bound is |e1| itself (tight on the e1 axis)
  ASSERT_TRUE(r.level.has_value());
  EXPECT_EQ(*r.level, r.v0);
  EXPECT_TRUE(CompareNear(*r.level_e1_bound, 0.1, Tol::Rel(16), 0.0));
}

TEST(EnvelopeTest, AnObserverErrorDecayingFasterThanRhoHolds) {
  // GIVEN only dtilde = D e^(-k t) (d = D e^(-k t), dhat = 0), k = 1 > rho/2
  const double D = 0.3, k = 1.0, dt = 0.01;
  ChannelSeries s = Zero(501, dt);
  for (std::size_t i = 0; i < s.t.size(); ++i) s.d[i] = D * std::exp(-k * s.t[i]);
  const EnvelopeReport r = MonitorEnvelope(s);
  // THEN xi is sup |d'| at the first interior instant: the central difference of the
  // exponential, D e^(-k dt) sinh(k dt)/dt, exactly
  EXPECT_TRUE(CompareNear(r.xi_observed, D * std::exp(-k * dt) * std::sinh(k * dt) / dt, Tol::Rel(64), 0.0));
  EXPECT_TRUE(CompareNear(r.m, r.xi_observed * r.xi_observed / 2, Tol::Rel(4), 0.0));
  // V = D^2 e^(-2 k t)/2 <= V0 e^(-t) <= B
  EXPECT_TRUE(r.held);
  EXPECT_FALSE(r.first_failure_s.has_value());
  EXPECT_LE(r.max_v_over_b, 1.0);
  EXPECT_TRUE(CompareNear(r.v[250], D * D * std::exp(-2 * k * s.t[250]) / 2, Tol::Rel(16), 0.0));
  EXPECT_TRUE(CompareNear(r.b[250], LyapunovEnvelope(r.v0, 1.0, r.m, s.t[250]), Tol::Rel(4), 0.0));
  EXPECT_GE(r.min_bound_margin, 0.0);  // e1 = 0 sits under any bound
}

TEST(EnvelopeTest, AGrowingDisturbanceErrorFailsAtTheFirstStep) {
  // GIVEN dtilde = D (1 + t): d' = D, so xi = D, M = D^2/2 = V0 and B(t) = V0 for all t,
  // while V = D^2 (1 + t)^2 / 2 grows
  const double D = 0.2;
  ChannelSeries s = Zero(201, 0.01);
  for (std::size_t i = 0; i < s.t.size(); ++i) s.d[i] = D * (1 + s.t[i]);
  const EnvelopeReport r = MonitorEnvelope(s);
  // (to the rounding of d amplified by the differences' 1/dt)
  EXPECT_TRUE(CompareNear(r.xi_observed, D, 1e-12, 0.0));
  EXPECT_TRUE(CompareNear(r.b[100], r.v0, 1e-12, 0.0));
  EXPECT_FALSE(r.held);
  EXPECT_EQ(*r.first_failure_s, 0.01);
  EXPECT_TRUE(CompareNear(r.max_v_over_b, 9.0, 1e-12, 0.0));  // (1 + 2)^2 at t = 2
}

TEST(EnvelopeTest, SinusoidalReferenceGivesTheDifferenceOperatorsExactValues) {
  // GIVEN perfect tracking of r' = A sin(w t) (e1 = 0, x2 = alpha = r') with the filter
  // giving the exact alpha' = A w cos(w t); dt puts the peaks of alpha'' on the grid
  const double A = 0.5, w = 2 * std::numbers::pi, dt = 0.01;
  ChannelSeries s = Zero(201, dt);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    s.r_dot[i] = s.x2[i] = A * std::sin(w * s.t[i]);
    s.xc_dot[i] = A * w * std::cos(w * s.t[i]);
  }
  const EnvelopeReport r = MonitorEnvelope(s);
  // THEN r_d = A w^2 times the three-point stencil's factor 2 (1 - cos(w dt)) / (w dt)^2
  const double stencil = 2 * (1 - std::cos(w * dt)) / (dt * dt);
  EXPECT_TRUE(CompareNear(r.r_d_observed, A * stencil, 1e-9, 0.0));
  EXPECT_LT(std::abs(r.r_d_observed - A * w * w), A * w * w * (w * dt) * (w * dt) / 12 * 1.01);
  // and ef = xc' - alpha'_difference = A cos(w t) (w - sin(w dt)/dt) inside
  const double ef_amp = A * (w - std::sin(w * dt) / dt);
  for (std::size_t i = 1; i + 1 < s.t.size(); ++i) {
    EXPECT_NEAR(r.ef[i], ef_amp * std::cos(w * s.t[i]), 1e-9) << "t " << s.t[i];
  }
  EXPECT_TRUE(r.held);
}

TEST(EnvelopeTest, ZeroRhoUsesTheLinearEnvelopeAndGivesNoLevel) {
  // GIVEN the paper's "before" observer gain l = 1 (rho = 0) and a constant state
  ChannelSeries s = Zero(11, 0.1);
  s.gains.l = 1.0;
  s.e1.assign(11, 0.05);
  const EnvelopeReport r = MonitorEnvelope(s);
  EXPECT_EQ(r.analysis.rho, 0.0);
  // THEN B = V0 + M t = V0 (M = 0): V = V0 holds with equality, and no level exists
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.b[10], r.v0);
  EXPECT_FALSE(r.level.has_value());
}

TEST(EnvelopeTest, ACrossedBarrierOrANonFiniteStateIsAFailure) {
  for (double bad : {0.5, -0.7, std::numeric_limits<double>::quiet_NaN(), HUGE_VAL}) {
    ChannelSeries s = Zero(21, 0.01);  // kb 0.5
    s.e1[7] = bad;
    const EnvelopeReport r = MonitorEnvelope(s);
    EXPECT_FALSE(r.held) << bad;
    // at the bad instant, or one before for a non-finite e1, whose alpha enters the
    // central difference of alpha' there
    EXPECT_EQ(*r.first_failure_s, std::isfinite(bad) ? s.t[7] : s.t[6]) << bad;
    EXPECT_TRUE(std::isinf(r.v[7])) << bad;
  }
}

TEST(EnvelopeTest, TheInputMismatchIsReportedAndARestingStateIsNotAFailure) {
  // GIVEN a state at rest whose V is at round-off level (1e-20) and grows to 1e-16
  ChannelSeries s = Zero(11, 0.1);
  for (std::size_t i = 0; i < s.t.size(); ++i) s.e1[i] = 1e-10 * (1.0 + static_cast<double>(i));
  s.input_mismatch.assign(11, 0.0);
  s.input_mismatch[4] = -0.25;
  const EnvelopeReport r = MonitorEnvelope(s);
  // THEN it holds (below the V of a 1e-6 kb error) and the largest |v_applied - v| is kept
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.input_mismatch_max, 0.25);
  // and a mismatch series of the wrong length is refused
  s.input_mismatch.pop_back();
  EXPECT_THROW(MonitorEnvelope(s), std::invalid_argument);
}

TEST(EnvelopeTest, BadSeriesAreRefused) {
  ChannelSeries s = Zero(10, 0.01);
  s.d.pop_back();
  EXPECT_THROW(MonitorEnvelope(s), std::invalid_argument);
  EXPECT_THROW(MonitorEnvelope(Zero(2, 0.01)), std::invalid_argument);
  EXPECT_THROW(MonitorEnvelope(Zero(10, 0.01, 0.0)), std::invalid_argument);
}

TEST(EnvelopeTest, PaperCase1EnvelopesHoldAndBoundTheError) {
  // GIVEN the paper's Case 1 with its own gains (IAOBS_PAPER, Table 3), in both modes
  const sim::Scenario sc = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml");
  for (sim::Mode m : {sim::Mode::kContinuous, sim::Mode::kSampled}) {
    sim::RunOptions o;
    o.gains = "IAOBS_PAPER";
    o.mode = m;
    const sim::SimulationResult r = sim::Simulate(sc, o);
    const std::vector<EnvelopeReport> envelopes = MonitorFlightEnvelopes(sc, r);
    ASSERT_EQ(envelopes.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      const EnvelopeReport& e = envelopes[i];
      // THEN every channel's V stays under its envelope, and so |e1| under its bound
      EXPECT_TRUE(e.held) << i << " " << sim::ModeName(m);
      EXPECT_GE(e.min_bound_margin, 0.0) << i;
      EXPECT_GT(e.analysis.rho, 0.0) << i;
      ASSERT_TRUE(e.level_e1_bound.has_value());
      EXPECT_LT(*e.level_e1_bound, sc.kb[i]);
      EXPECT_GE(*e.level_e1_bound, r.channels[i].max_abs_error) << i;
      EXPECT_EQ(e.v.size(), r.samples.size());
    }
  }
  // and a PID run has no envelope (no BLF)
  sim::RunOptions p;
  p.gains = "PID";
  EXPECT_TRUE(MonitorFlightEnvelopes(sc, sim::Simulate(sc, p)).empty());
}

}  // namespace
}  // namespace tricert::verify
