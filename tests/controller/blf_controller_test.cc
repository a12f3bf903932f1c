// Tests of controller/blf_controller.h: the six-channel BLF controller (doc 01 s4-6).
// Sign conventions (doc 01 s1): NED, h = -z, positive pitch nose up, positive roll right
// wing down; ux = -(cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi)),
// uy = -(cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi)).

#include "controller/blf_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <string>
#include <utility>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kMass = 9.0, kG = 9.8;
constexpr std::array<double, 3> kJ{2.1653, 2.5376, 0.6027};

/// The paper's IAOBS_PAPER set (Table 3 "after", doc 01 s6) with the doc 01 s7 barriers and damping.
ControllerConfig MakeConfig() {
  ControllerConfig c;
  const ChannelGains pos{1.0, 2.0, 10.0, 0.2};
  const ChannelGains att{7.4261, 4.2764, 1.3285, 0.2265};
  const double kb[6] = {0.5, 1.0, 1.0, 0.35, 0.35, 0.5};
  for (int i = 0; i < 6; ++i) {
    c.channels[i].gains = i < 3 ? pos : att;
    c.channels[i].kb = kb[i];
    c.channels[i].a = i < 3 ? -0.2 / kMass : -0.1 / kJ[i - 3];
  }
  c.mass_kg = kMass;
  c.gravity_m_s2 = kG;
  c.inertia_kg_m2 = kJ;
  return c;
}

/// Hover at (h, x, y) = (10, 0, 0), level, heading psi, at rest.
template <typename T>
Measurement<T> HoverMeasurement(T psi = T(0)) {
  Measurement<T> y{};
  y[0] = T(10);
  y[10] = psi;
  return y;
}
template <typename T>
Reference<T> HoverReference(T psi = T(0)) {
  Reference<T> r;
  r.pos = {T(10), T(0), T(0)};
  r.yaw = psi;
  return r;
}

/// Output at a measurement with the controller freshly initialised there.
template <typename T>
ControllerOutput<T> OutputAt(const BlfController<T>& ctrl, const Measurement<T>& y,
                             const Reference<T>& ref) {
  return ctrl.CalcOutput(y, ref, ctrl.InitialState(y, ref));
}

// The step and the continuous form never throw (doc 00), for every scalar.
template <typename T>
constexpr bool kStepIsNoexcept =
    noexcept(std::declval<const BlfController<T>&>().Step(
        std::declval<const T&>(), std::declval<const Measurement<T>&>(),
        std::declval<const Reference<T>&>(), std::declval<ControllerState<T>*>())) &&
    noexcept(std::declval<const BlfController<T>&>().CalcOutput(
        std::declval<const Measurement<T>&>(), std::declval<const Reference<T>&>(),
        std::declval<const ControllerState<T>&>())) &&
    noexcept(std::declval<const BlfController<T>&>().CalcStateDerivative(
        std::declval<const ControllerOutput<T>&>(), std::declval<const ControllerState<T>&>())) &&
    noexcept(std::declval<const BlfController<T>&>().InitialState(
        std::declval<const Measurement<T>&>(), std::declval<const Reference<T>&>()));
static_assert(kStepIsNoexcept<double>);
static_assert(kStepIsNoexcept<float>);

// ---- Tests over every scalar ----

template <typename T>
class BlfControllerAllScalarsTest : public ::testing::Test {};
TYPED_TEST_SUITE(BlfControllerAllScalarsTest, ::tricert::testing::FlightScalars);

TYPED_TEST(BlfControllerAllScalarsTest, HoverAtReferenceGivesWeightAndNoMoments) {
  using T = TypeParam;
  // GIVEN hover exactly at the reference, heading 0.3 rad, controller initialised there
  const BlfController<T> ctrl(MakeConfig());
  const auto y = HoverMeasurement<T>(T(0.3));
  const auto ref = HoverReference<T>(T(0.3));
  // WHEN the output is computed
  const auto out = OutputAt(ctrl, y, ref);
  // THEN u1 = m g: every error term is exactly zero, so u1 = m (0 + g) / 1 carries the
  // rounding of m, g (exact in double, 1 each in float) and of the product: 2 eps allowed
  EXPECT_TRUE(CompareNear(static_cast<double>(out.u1_N), kMass * kG, Tolerance<T>::Rel(2), 0.0));
  // AND no moment, no thrust tilt and level attitude references (all exactly zero)
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out.moment_Nm[i], T(0)) << i;
  EXPECT_EQ(out.ux, T(0));
  EXPECT_EQ(out.uy, T(0));
  EXPECT_EQ(out.attitude_cmd[0], T(0));
  EXPECT_EQ(out.attitude_cmd[1], T(0));
  EXPECT_EQ(out.attitude_cmd[2], T(0.3));
  EXPECT_EQ(out.status, kStatusOk);
}

TYPED_TEST(BlfControllerAllScalarsTest, StepIsCalcOutputPlusForwardEuler) {
  using T = TypeParam;
  // GIVEN a state off the reference, with non-zero filter and observer states
  const BlfController<T> ctrl(MakeConfig());
  Measurement<T> y{};
  const T vals[12] = {T(9.8), T(0.1), T(0.3), T(-0.2), T(-0.2), T(0.05),
                      T(0.05), T(0.2), T(-0.04), T(-0.1), T(0.1), T(0.02)};
  std::copy(vals, vals + 12, y.begin());
  Reference<T> ref = HoverReference<T>(T(0.05));
  ref.pos_dot = {T(0.1), T(0.2), T(-0.1)};
  ControllerState<T> s0 = ctrl.InitialState(y, ref);
  for (int i = 0; i < 6; ++i) {
    s0.channel[i].xc += T(0.1) * T(i + 1);
    s0.channel[i].p += T(-0.2) * T(i);
  }
  s0.attitude_filter[0].q_dot = T(0.3);
  const T dt = T(0.01);
  // WHEN one sample is stepped
  ControllerState<T> s1 = s0;
  const auto out_step = ctrl.Step(dt, y, ref, &s1);
  // THEN the output is CalcOutput's and the states moved by dt times CalcStateDerivative,
  // bit for bit (the same operations in the same order)
  const auto out = ctrl.CalcOutput(y, ref, s0);
  const auto d = ctrl.CalcStateDerivative(out, s0);
  EXPECT_EQ(out_step.u1_N, out.u1_N);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out_step.moment_Nm[i], out.moment_Nm[i]);
  EXPECT_EQ(out_step.status, out.status);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(s1.channel[i].xc, s0.channel[i].xc + dt * d.channel[i].xc) << i;
    EXPECT_EQ(s1.channel[i].p, s0.channel[i].p + dt * d.channel[i].p) << i;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s1.attitude_filter[i].q, s0.attitude_filter[i].q + dt * d.attitude_filter[i].q) << i;
    EXPECT_EQ(s1.attitude_filter[i].q_dot, s0.attitude_filter[i].q_dot + dt * d.attitude_filter[i].q_dot) << i;
  }
  // AND the step actually moved something (the test is not vacuous)
  EXPECT_NE(s1.channel[1].xc, s0.channel[1].xc);
  EXPECT_NE(s1.attitude_filter[1].q_dot, s0.attitude_filter[1].q_dot);
}

// ---- Double-only behaviour ----

TEST(BlfControllerTest, ShippedConfigValidates) {
  // GIVEN the doc 01 s6-7 configuration WHEN validated THEN it passes
  EXPECT_NO_THROW(ValidateOrThrow(MakeConfig(), "controller"));
}

TEST(BlfControllerTest, ValidateNamesFieldValueAndRange) {
  // GIVEN one bad field at a time WHEN validated THEN the message names the path, the
  // value and the accepted range
  auto msg = [](ControllerConfig c) {
    try {
      ValidateOrThrow(c, "ctrl");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ControllerConfig c = MakeConfig();
  c.channels[model::kPitch].kb = 0.0;
  EXPECT_EQ(msg(c), "ctrl.channel.pitch.kb = 0 rad: expected a value > 0 rad");
  c = MakeConfig();
  c.channels[model::kY].gains.tau_s = -0.1;
  EXPECT_EQ(msg(c), "ctrl.channel.y.tau_s = -0.1 s: expected a value > 0 s");
  c = MakeConfig();
  c.channels[model::kAltitude].barrier_clamp_fraction = 1.0;
  EXPECT_EQ(msg(c), "ctrl.channel.altitude.barrier_clamp_fraction = 1: expected a value in (0, 1)");
  c = MakeConfig();
  c.inertia_kg_m2[2] = -1.0;
  EXPECT_EQ(msg(c), "ctrl.inertia_kg_m2.z = -1 kg m^2: expected a value > 0 kg m^2");
  c = MakeConfig();
  c.attitude_limit_rad = 2.0;
  EXPECT_EQ(msg(c), "ctrl.attitude_limit_rad = 2 rad: expected a value in (0, pi/2) rad");
  c = MakeConfig();
  c.thrust_min_N = 100.0;
  c.thrust_max_N = 50.0;
  EXPECT_EQ(msg(c), "ctrl.thrust_max_N = 50 N: expected a value > 100 N (bound: thrust_min_N)");
  c = MakeConfig();
  c.tilt_cos_guard = 0.0;
  EXPECT_EQ(msg(c), "ctrl.tilt_cos_guard = 0: expected a value in (0, 1]");
}

TEST(BlfControllerTest, InitialStateStartsAttitudeFilterAtTheMeasuredAttitude) {
  // GIVEN a tilted, rotating vehicle off the position reference (Case 1's start)
  const BlfController<double> ctrl(MakeConfig());
  Measurement<double> y{};
  y[0] = 9.7;
  y[2] = 0.5;
  y[4] = -0.3;
  y[6] = 0.1;
  y[7] = 0.4;
  y[8] = -0.1;
  y[10] = 0.2;
  const auto ref = HoverReference<double>();
  // WHEN initialised
  const auto s = ctrl.InitialState(y, ref);
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the filter sits at the measured attitude with zero rate, so the attitude errors
  // start at zero whatever the position loop demands (doc 01 s7)
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.attitude_filter[i].q, y[6 + 2 * i]);
    EXPECT_EQ(s.attitude_filter[i].q_dot, 0.0);
    EXPECT_EQ(out.channel[3 + i].e1, 0.0);
  }
  // AND every observer starts at dhat = 0 and every filter at xc' = 0 (within one rounding
  // of l x2 for dhat: l = 10 or 1.3285, |x2| <= 0.4)
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(CompareNear(out.channel[i].dhat, 0.0, 0.0, Tolerance<double>::Rel(1) * 10 * 0.4)) << i;
    EXPECT_EQ(out.channel[i].xc_dot, 0.0) << i;
  }
}

TEST(BlfControllerTest, PositionErrorsGiveTheRightAttitudeReferences) {
  const BlfController<double> ctrl(MakeConfig());
  const auto ref = HoverReference<double>();
  {
    // GIVEN the vehicle 0.2 m south of (below in x) its reference, heading north
    auto y = HoverMeasurement<double>();
    y[2] = -0.2;
    // WHEN the output is computed
    const auto out = OutputAt(ctrl, y, ref);
    // THEN it pitches nose down to accelerate north: theta_d < 0, no roll, ux > 0
    EXPECT_GT(out.ux, 0.0);
    EXPECT_LT(out.attitude_cmd[1], 0.0);
    EXPECT_EQ(out.attitude_cmd[0], 0.0);
  }
  {
    // GIVEN the vehicle 0.2 m west of (below in y) its reference
    auto y = HoverMeasurement<double>();
    y[4] = -0.2;
    const auto out = OutputAt(ctrl, y, ref);
    // THEN it rolls right (right wing down) to accelerate east: phi_d > 0, no pitch
    EXPECT_GT(out.uy, 0.0);
    EXPECT_GT(out.attitude_cmd[0], 0.0);
    EXPECT_EQ(out.attitude_cmd[1], 0.0);
  }
  {
    // GIVEN heading east (psi = pi/2) and 0.2 m south of the reference
    auto y = HoverMeasurement<double>(std::numbers::pi / 2);
    y[2] = -0.2;
    const auto out = OutputAt(ctrl, y, HoverReference<double>(std::numbers::pi / 2));
    // THEN north is to the left: it rolls left, and barely pitches (cos(pi/2) ~ 6e-17)
    EXPECT_LT(out.attitude_cmd[0], 0.0);
    EXPECT_TRUE(CompareNear(out.attitude_cmd[1], 0.0, 0.0, Tolerance<double>::Rel(4)));
  }
  {
    // GIVEN the vehicle 0.1 m below its altitude reference
    auto y = HoverMeasurement<double>();
    y[0] = 9.9;
    const auto out = OutputAt(ctrl, y, ref);
    // THEN the thrust exceeds the weight; and 0.1 m above, it is below the weight
    EXPECT_GT(out.u1_N, kMass * kG);
    y[0] = 10.1;
    EXPECT_LT(OutputAt(ctrl, y, ref).u1_N, kMass * kG);
  }
}

TEST(BlfControllerTest, AttitudeReferencesReproduceTheCommandedThrustDirection) {
  // GIVEN 200 seeded random position errors (small enough not to saturate) and headings
  const BlfController<double> ctrl(MakeConfig());
  const CounterRng rng(31, 0);
  int checked = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const double psi = std::numbers::pi * (2 * rng.Uniform(k, 0) - 1);
    auto y = HoverMeasurement<double>(psi);
    const auto ref = HoverReference<double>(psi);
    y[2] = 0.3 * (2 * rng.Uniform(k, 1) - 1);
    y[4] = 0.3 * (2 * rng.Uniform(k, 2) - 1);
    y[0] = 10.0 + 0.2 * (2 * rng.Uniform(k, 3) - 1);
    // WHEN the attitude references are computed
    const auto out = OutputAt(ctrl, y, ref);
    if (out.status & kAttitudeRefSaturated) continue;
    ++checked;
    // THEN the thrust direction of (phi_d, theta_d, psi_d), computed by the plant's
    // ThrustDirection, is the commanded (ux, uy) (doc 01 s4 inverted): a few roundings,
    // with asin's condition 1/cos(0.4) ~ 1.1 at most: 16 eps
    double ux = 0, uy = 0;
    model::ThrustDirection(out.attitude_cmd[0], out.attitude_cmd[1], out.attitude_cmd[2], &ux, &uy);
    EXPECT_TRUE(CompareNear(ux, out.ux, 0.0, Tolerance<double>::Rel(16))) << "k=" << k;
    EXPECT_TRUE(CompareNear(uy, out.uy, 0.0, Tolerance<double>::Rel(16))) << "k=" << k;
    // AND ux = m v_x / u1 (the position loop's law)
    EXPECT_TRUE(CompareNear(out.ux, kMass * out.channel[1].v / out.u1_N, Tolerance<double>::Rel(4), 0.0));
  }
  EXPECT_GT(checked, 100);
}

TEST(BlfControllerTest, AttitudeReferencesSaturateAtTheLimit) {
  // GIVEN a position error of 0.9 kb in x (v_x ~ 12 m/s^2, far beyond tan(0.4) g)
  const ControllerConfig cfg = MakeConfig();
  const BlfController<double> ctrl(cfg);
  auto y = HoverMeasurement<double>();
  y[2] = -0.9;
  // WHEN the output is computed
  auto out = OutputAt(ctrl, y, HoverReference<double>());
  // THEN theta_d = -attitude_limit (asin(sin(0.4)) within 2 roundings) and the bit is set
  EXPECT_TRUE(out.status & kAttitudeRefSaturated);
  EXPECT_TRUE(CompareNear(out.attitude_cmd[1], -cfg.attitude_limit_rad, Tolerance<double>::Rel(2), 0.0));
  EXPECT_EQ(out.attitude_cmd[0], 0.0);
  // AND the same in y gives +limit in roll
  y = HoverMeasurement<double>();
  y[4] = -0.9;
  out = OutputAt(ctrl, y, HoverReference<double>());
  EXPECT_TRUE(out.status & kAttitudeRefSaturated);
  EXPECT_TRUE(CompareNear(out.attitude_cmd[0], cfg.attitude_limit_rad, Tolerance<double>::Rel(2), 0.0));
  // AND both at once keep both within the limit
  y[2] = 0.9;
  out = OutputAt(ctrl, y, HoverReference<double>());
  EXPECT_LE(std::abs(out.attitude_cmd[0]), cfg.attitude_limit_rad * (1 + Tolerance<double>::Rel(2)));
  EXPECT_LE(std::abs(out.attitude_cmd[1]), cfg.attitude_limit_rad * (1 + Tolerance<double>::Rel(2)));
  EXPECT_GT(out.attitude_cmd[1], 0.0);  // x above x_d: nose up
  // AND a small error does not set the bit
  y = HoverMeasurement<double>();
  y[2] = -0.05;
  EXPECT_FALSE(OutputAt(ctrl, y, HoverReference<double>()).status & kAttitudeRefSaturated);
}

TEST(BlfControllerTest, MomentLimitClampsAndTheObserverSeesTheClampedMoment) {
  // GIVEN a moment limit of 1 N m and a roll 0.2 rad right of its (filtered) reference 0
  ControllerConfig cfg = MakeConfig();
  cfg.moment_limit_Nm = {1.0, 1.0, 1.0};
  const BlfController<double> ctrl(cfg);
  auto y = HoverMeasurement<double>();
  y[6] = 0.2;
  const auto ref = HoverReference<double>();
  auto s = ctrl.InitialState(y, ref);
  s.attitude_filter[0].q = 0.0;
  // WHEN the output is computed
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the roll channel asks for far more than 1 N m of negative moment, gets -1, and
  // kMomentSaturated is set
  ASSERT_LT(kJ[0] * out.channel[3].v, -1.0);
  EXPECT_EQ(out.moment_Nm[0], -1.0);
  EXPECT_TRUE(out.status & kMomentSaturated);
  // AND the observer's known part is the clamped moment: v_applied = M / Jx
  EXPECT_TRUE(CompareNear(out.v_applied[3], -1.0 / kJ[0], Tolerance<double>::Rel(1), 0.0));
  const auto d = ctrl.CalcStateDerivative(out, s);
  const double l = cfg.channels[3].gains.l;
  EXPECT_TRUE(CompareNear(d.channel[3].p, -l * (cfg.channels[3].a * y[7] + out.v_applied[3] + out.channel[3].dhat),
                          Tolerance<double>::Rel(4), 0.0));
  // AND the other axes, at their references, are untouched
  EXPECT_EQ(out.moment_Nm[1], 0.0);
  EXPECT_EQ(out.moment_Nm[2], 0.0);
}

TEST(BlfControllerTest, ThrustIsClampedToItsLimits) {
  ControllerConfig cfg = MakeConfig();
  cfg.thrust_min_N = 50.0;
  cfg.thrust_max_N = 95.0;
  const BlfController<double> ctrl(cfg);
  const auto ref = HoverReference<double>();
  // GIVEN 0.3 m below the altitude reference (u1 would be ~ 97.4 N: v_h = -c_b e2 - B ~ 1.02)
  auto y = HoverMeasurement<double>();
  y[0] = 9.7;
  // WHEN the output is computed THEN u1 = thrust_max and kThrustSaturated
  auto out = OutputAt(ctrl, y, ref);
  EXPECT_EQ(out.u1_N, 95.0);
  EXPECT_TRUE(out.status & kThrustSaturated);
  // AND the altitude observer sees the applied thrust: v_applied = u1 / m - g (level)
  EXPECT_TRUE(CompareNear(out.v_applied[0], 95.0 / kMass - kG, 0.0, Tolerance<double>::Rel(4) * 20.0));
  EXPECT_GT(out.channel[0].v, out.v_applied[0]);
  // GIVEN 0.45 m above it (u1 would be ~ 34 N: v_h ~ -6) THEN u1 = thrust_min
  y[0] = 10.45;
  out = OutputAt(ctrl, y, ref);
  EXPECT_EQ(out.u1_N, 50.0);
  EXPECT_TRUE(out.status & kThrustSaturated);
  // AND at the reference neither bit
  EXPECT_FALSE(OutputAt(ctrl, HoverMeasurement<double>(), ref).status & kThrustSaturated);
}

TEST(BlfControllerTest, ObserversSeeTheThrustAsAppliedThroughTheMeasuredAttitude) {
  // GIVEN the vehicle at its position reference but pitched 0.1 rad nose down and rolled
  // 0.05 rad, heading 0.3 rad (so the commanded direction ux = uy = 0 differs from the
  // direction the thrust really has)
  const BlfController<double> ctrl(MakeConfig());
  auto y = HoverMeasurement<double>(0.3);
  y[6] = 0.05;
  y[8] = -0.1;
  const auto out = OutputAt(ctrl, y, HoverReference<double>(0.3));
  ASSERT_EQ(out.ux, 0.0);
  // WHEN the observers' known parts are formed
  // THEN they use the applied thrust along the measured direction (doc 01 s6), so that the
  // attitude loop's lag is not estimated as a disturbance: v_applied = u1 (ux, uy)_meas / m
  // and cos(phi) cos(theta) u1 / m - g (a few roundings of g-sized terms: 8 eps of 2 g)
  double ux = 0, uy = 0;
  model::ThrustDirection(y[6], y[8], y[10], &ux, &uy);
  const double tol = Tolerance<double>::Rel(8) * 2 * kG;
  EXPECT_TRUE(CompareNear(out.v_applied[1], out.u1_N * ux / kMass, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.v_applied[2], out.u1_N * uy / kMass, 0.0, tol));
  EXPECT_TRUE(CompareNear(out.v_applied[0], std::cos(y[6]) * std::cos(y[8]) * out.u1_N / kMass - kG, 0.0, tol));
  EXPECT_GT(out.v_applied[1], 0.5);  // nose down: the thrust pushes north
  // AND u1 compensates the tilt: cos(phi) cos(theta) u1 = m (v_h + g)
  EXPECT_TRUE(CompareNear(out.v_applied[0], out.channel[0].v, 0.0, tol));
}

TEST(BlfControllerTest, TiltGuardAndThrustFloor) {
  const BlfController<double> ctrl(MakeConfig());
  const auto ref = HoverReference<double>();
  // GIVEN a measured roll of 1.2 rad (cos = 0.36 below the guard 0.5), filter at it
  auto y = HoverMeasurement<double>();
  y[6] = 1.2;
  auto out = OutputAt(ctrl, y, ref);
  // THEN u1 = m g / 0.5, not m g / 0.36, and kTiltGuard is set
  EXPECT_TRUE(out.status & kTiltGuard);
  EXPECT_TRUE(CompareNear(out.u1_N, kMass * kG / 0.5, Tolerance<double>::Rel(4), 0.0));
  // GIVEN 0.49 m above the altitude reference (u1 clamps to thrust_min = 0)
  y = HoverMeasurement<double>();
  y[0] = 10.49;
  y[2] = -0.1;
  out = OutputAt(ctrl, y, ref);
  // THEN ux uses the floor 0.1 m g: finite, positive, and kThrustFloor is set
  EXPECT_EQ(out.u1_N, 0.0);
  EXPECT_TRUE(out.status & kThrustFloor);
  EXPECT_TRUE(CompareNear(out.ux, kMass * out.channel[1].v / (0.1 * kMass * kG), Tolerance<double>::Rel(4), 0.0));
}

TEST(BlfControllerTest, StatusIsTheOrOfTheChannels) {
  // GIVEN a pitch measurement beyond its barrier (0.4 rad vs kb 0.35) with the filter at 0
  const BlfController<double> ctrl(MakeConfig());
  auto y = HoverMeasurement<double>();
  y[8] = 0.4;
  const auto ref = HoverReference<double>();
  auto s = ctrl.InitialState(y, ref);
  s.attitude_filter[1].q = 0.0;
  // WHEN the output is computed THEN the pitch channel's bits reach the controller's word
  const auto out = ctrl.CalcOutput(y, ref, s);
  EXPECT_EQ(out.channel[4].status, kBarrierClamped | kBarrierCrossed);
  EXPECT_EQ(out.status & (kBarrierClamped | kBarrierCrossed), kBarrierClamped | kBarrierCrossed);
  EXPECT_TRUE(std::isfinite(out.moment_Nm[1]));
  EXPECT_LT(out.moment_Nm[1], 0.0);  // nose up too far: pitch down
}

TEST(BlfControllerTest, StateDerivativeFeedsTheCommandFilter) {
  // GIVEN an x error that demands a pitch reference, filter at rest at 0
  const ControllerConfig cfg = MakeConfig();
  const BlfController<double> ctrl(cfg);
  auto y = HoverMeasurement<double>();
  y[2] = -0.2;
  const auto ref = HoverReference<double>();
  const auto s = ctrl.InitialState(y, ref);
  const auto out = ctrl.CalcOutput(y, ref, s);
  // WHEN the derivative is taken
  const auto d = ctrl.CalcStateDerivative(out, s);
  // THEN q'' = wn^2 (theta_d - q) - 2 zeta wn q' = 400 theta_d (q = q' = 0)
  const double wn = cfg.command_filter_wn_rad_s;
  EXPECT_EQ(d.attitude_filter[1].q, 0.0);
  EXPECT_TRUE(CompareNear(d.attitude_filter[1].q_dot, wn * wn * out.attitude_cmd[1], Tolerance<double>::Rel(2), 0.0));
  EXPECT_LT(d.attitude_filter[1].q_dot, 0.0);
}

TEST(BlfControllerTest, IdealAttitudeInvertsTheThrustVectorExactly) {
  // GIVEN the position-only controller (Case 2) and 200 seeded random position states
  ControllerConfig cfg = MakeConfig();
  cfg.ideal_attitude = true;
  const BlfController<double> ctrl(cfg);
  EXPECT_EQ(ctrl.num_active_channels(), 3);
  const CounterRng rng(5, 2);
  int checked = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    auto u = [&](std::uint64_t j, double half) { return half * (2 * rng.Uniform(k, j) - 1); };
    Measurement<double> y{};
    y[0] = 10.0 + u(0, 0.2);
    y[1] = u(1, 0.3);
    y[2] = u(2, 0.3);
    y[3] = u(3, 0.3);
    y[4] = 0.3 * (2 * rng.Uniform(k + 1000, 0) - 1);
    y[5] = 0.3 * (2 * rng.Uniform(k + 1000, 1) - 1);
    y[7] = 5.0;  // attitude states are ignored
    const auto ref = HoverReference<double>(std::numbers::pi * (2 * rng.Uniform(k + 1000, 2) - 1));
    // WHEN the output is computed
    const auto out = OutputAt(ctrl, y, ref);
    if (out.status != kStatusOk) continue;
    ++checked;
    const double vh = out.channel[0].v, vx = out.channel[1].v, vy = out.channel[2].v;
    // THEN u1 = m |(v_x, v_y, v_h + g)| and the applied input terms are the commanded ones
    // (the chain norm -> asin -> sin/cos -> product carries ~10 roundings, each amplified
    // at most 1/cos(0.4) ~ 1.1 by asin: 16 eps relative of u1, or of g for the v's)
    const double norm = kMass * std::sqrt(vx * vx + vy * vy + (vh + kG) * (vh + kG));
    EXPECT_TRUE(CompareNear(out.u1_N, norm, Tolerance<double>::Rel(16), 0.0)) << "k=" << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(out.v_applied[i], out.channel[i].v, 0.0, Tolerance<double>::Rel(16) * 2 * kG))
          << "k=" << k << " channel " << i;
    }
    // AND (ux, uy) is the thrust direction of the attitude references
    double ux = 0, uy = 0;
    model::ThrustDirection(out.attitude_cmd[0], out.attitude_cmd[1], out.attitude_cmd[2], &ux, &uy);
    EXPECT_TRUE(CompareNear(out.ux, ux, 0.0, Tolerance<double>::Rel(4)));
    EXPECT_TRUE(CompareNear(out.uy, uy, 0.0, Tolerance<double>::Rel(4)));
    // AND no moment is commanded and the attitude channels are idle
    for (int i = 0; i < 3; ++i) EXPECT_EQ(out.moment_Nm[i], 0.0);
    const auto d = ctrl.CalcStateDerivative(out, ctrl.InitialState(y, ref));
    for (int i = 3; i < 6; ++i) EXPECT_EQ(d.channel[i].p, 0.0);
  }
  EXPECT_GT(checked, 150);
}

TEST(BlfControllerTest, IdealAttitudeSaturatedKeepsTheVerticalComponent) {
  // GIVEN the position-only controller and a large x error (attitude limit binds)
  ControllerConfig cfg = MakeConfig();
  cfg.ideal_attitude = true;
  const BlfController<double> ctrl(cfg);
  auto y = HoverMeasurement<double>();
  y[2] = -0.9;
  // WHEN the output is computed
  const auto out = OutputAt(ctrl, y, HoverReference<double>());
  // THEN the attitude saturates, and u1 still produces the demanded vertical acceleration:
  // cos(phi) cos(theta) u1 / m - g = v_h (3 roundings of g-sized numbers, 8 eps)
  EXPECT_TRUE(out.status & kAttitudeRefSaturated);
  EXPECT_TRUE(CompareNear(out.attitude_cmd[1], -cfg.attitude_limit_rad, Tolerance<double>::Rel(2), 0.0));
  EXPECT_TRUE(CompareNear(out.v_applied[0], out.channel[0].v, 0.0, Tolerance<double>::Rel(8) * kG));
  EXPECT_LT(out.v_applied[1], out.channel[1].v);  // the horizontal demand is not met
}

// ---- float vs double of the whole controller ----

/// First-order rounding bound of one channel's v computed in T (derived in
/// blf_channel_test.cc, MatchesDoubleReference): 2u (11 S + (11 + 10 s tan s) |B|).
template <typename T>
double ChannelVBound(const ChannelConfig& c, const ChannelInput<double>& in,
                     const ChannelState<double>& st, const ChannelOutput<double>& out) {
  const double e1 = out.e1, s = std::numbers::pi * e1 * e1 / (2 * c.kb * c.kb);
  const double S = std::abs(c.a * in.x2) + std::abs(st.p) + std::abs(c.gains.l * in.x2) +
                   (std::abs(out.alpha) + std::abs(st.xc)) / c.gains.tau_s +
                   c.gains.c_b * (std::abs(in.x2) + std::abs(in.r_dot) + c.gains.c_a * std::abs(e1));
  return Tolerance<T>::Rel(1) * (11 * S + (11 + 10 * s * std::tan(s)) * std::abs(out.barrier));
}

template <typename T>
class BlfControllerScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(BlfControllerScalarTest, ::tricert::testing::ReducedPrecisionScalars);

TYPED_TEST(BlfControllerScalarTest, MatchesDoubleReference) {
  using T = TypeParam;
  // GIVEN the shipped configuration and 1000 seeded random states: position errors up to
  // 0.6 kb, attitudes up to 0.3 rad with attitude errors up to 0.9 kb, filter states within
  // 0.2 of alpha (|xc'| <= 1) and |dhat| <= 1, so that no thrust limit or floor is reached;
  // the same T values are given to both controllers
  const ControllerConfig cfg = MakeConfig();
  const BlfController<T> ctrl_t(cfg);
  const BlfController<double> ctrl_d(cfg);
  const CounterRng rng(77, 3);
  const double u = Tolerance<T>::Rel(0.5);  // unit roundoff eps/2
  double worst_rel_u1 = 0.0, worst_rel_m = 0.0, worst_abs_att = 0.0;
  int saturated = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    std::uint64_t draw = 0;
    auto uni = [&](double lo, double hi) {
      const double v = lo + (hi - lo) * rng.Uniform(16 * k + draw / 4, draw % 4);  // 64 draws per k, disjoint
      ++draw;  // (37 are used)
      return v;
    };
    Measurement<T> y;
    Reference<T> ref;
    ControllerState<T> st;
    ref.pos = {static_cast<T>(uni(5, 15)), static_cast<T>(uni(-5, 5)), static_cast<T>(uni(-5, 5))};
    ref.pos_dot = {static_cast<T>(uni(-1, 1)), static_cast<T>(uni(-1, 1)), static_cast<T>(uni(-1, 1))};
    ref.yaw = static_cast<T>(uni(-3, 3));
    for (int i = 0; i < 3; ++i) {
      const double kb = cfg.channels[i].kb;
      y[2 * i] = static_cast<T>(static_cast<double>(ref.pos[i]) + uni(-0.6, 0.6) * kb);
      y[2 * i + 1] = static_cast<T>(uni(-0.5, 0.5));
    }
    for (int i = 0; i < 3; ++i) {
      const double q = i == 2 ? static_cast<double>(ref.yaw) + uni(-0.2, 0.2) : uni(-0.3, 0.3);
      st.attitude_filter[i] = {static_cast<T>(q), static_cast<T>(uni(-1, 1))};
      y[6 + 2 * i] = static_cast<T>(q + uni(-0.9, 0.9) * (1 - 1e-6) * cfg.channels[3 + i].kb);
      y[7 + 2 * i] = static_cast<T>(uni(-1, 1));
    }
    for (int i = 0; i < 6; ++i) {
      const double x1 = y[i < 3 ? 2 * i : 6 + 2 * (i - 3)];
      const double r = i < 3 ? static_cast<double>(ref.pos[i]) : static_cast<double>(st.attitude_filter[i - 3].q);
      const double r_dot = i < 3 ? static_cast<double>(ref.pos_dot[i]) : static_cast<double>(st.attitude_filter[i - 3].q_dot);
      const double alpha = r_dot - cfg.channels[i].gains.c_a * (x1 - r);
      st.channel[i].xc = static_cast<T>(alpha + uni(-0.2, 0.2));
      const double x2 = y[i < 3 ? 2 * i + 1 : 7 + 2 * (i - 3)];
      st.channel[i].p = static_cast<T>(uni(-1, 1) - cfg.channels[i].gains.l * x2);
    }
    // (exact conversions of the same T values)
    Measurement<double> yd;
    for (int i = 0; i < 12; ++i) yd[i] = y[i];
    Reference<double> refd;
    for (int i = 0; i < 3; ++i) refd.pos[i] = ref.pos[i], refd.pos_dot[i] = ref.pos_dot[i];
    refd.yaw = ref.yaw;
    ControllerState<double> sd;
    for (int i = 0; i < 6; ++i) sd.channel[i] = {st.channel[i].xc, st.channel[i].p};
    for (int i = 0; i < 3; ++i) sd.attitude_filter[i] = {st.attitude_filter[i].q, st.attitude_filter[i].q_dot};

    // WHEN both controllers compute the output
    const auto ot = ctrl_t.CalcOutput(y, ref, st);
    const auto od = ctrl_d.CalcOutput(yd, refd, sd);
    ASSERT_EQ(ot.status, od.status) << "k=" << k << ": a limit decided differently";
    ASSERT_EQ(od.status & ~static_cast<std::uint32_t>(kAttitudeRefSaturated), kStatusOk) << "k=" << k;
    saturated += (od.status & kAttitudeRefSaturated) != 0;

    // THEN each channel's v is within its bound (see ChannelVBound)
    std::array<double, 6> tol_v{};
    for (int i = 0; i < 6; ++i) {
      tol_v[i] = ChannelVBound<T>(cfg.channels[i], od.input[i], sd.channel[i], od.channel[i]);
      EXPECT_TRUE(CompareNear(static_cast<double>(ot.channel[i].v), od.channel[i].v, 0.0, tol_v[i]))
          << "k=" << k << " channel " << model::ChannelName(i);
    }
    // AND the moments M = J v: J's rounding and the product add 2u |M|
    for (int i = 0; i < 3; ++i) {
      const double tol = kJ[i] * tol_v[3 + i] + 2 * u * std::abs(od.moment_Nm[i]);
      EXPECT_TRUE(CompareNear(static_cast<double>(ot.moment_Nm[i]), od.moment_Nm[i], 0.0, 2 * tol))
          << "k=" << k << " moment " << i;
      worst_rel_m = std::max(worst_rel_m, std::abs(ot.moment_Nm[i] - od.moment_Nm[i]) / std::abs(od.moment_Nm[i]));
    }
    // AND the thrust u1 = m (v_h + g) / (cos(phi) cos(theta)): relative error
    //   (tol_vh + 2u (|v_h| + g)) / |v_h + g|  (v_h, g's rounding, the sum)
    //   + 8u  (m, the product, two cosines of 1 ulp, their product, the quotient); doubled
    const double vh = od.channel[0].v;
    const double rel_u1 = (tol_v[0] + 2 * u * (std::abs(vh) + kG)) / std::abs(vh + kG) + 8 * u;
    EXPECT_TRUE(CompareNear(static_cast<double>(ot.u1_N), od.u1_N, 2 * rel_u1, 0.0)) << "k=" << k;
    worst_rel_u1 = std::max(worst_rel_u1, std::abs(ot.u1_N - od.u1_N) / od.u1_N);
    // AND the thrust direction ux = m v_x / u1: |d ux| <= (m/u1) tol_vx + |ux| (rel_u1 + 3u)
    const double tol_ux = kMass / od.u1_N * tol_v[1] + std::abs(od.ux) * (rel_u1 + 3 * u);
    const double tol_uy = kMass / od.u1_N * tol_v[2] + std::abs(od.uy) * (rel_u1 + 3 * u);
    EXPECT_TRUE(CompareNear(static_cast<double>(ot.ux), od.ux, 0.0, 2 * tol_ux)) << "k=" << k;
    EXPECT_TRUE(CompareNear(static_cast<double>(ot.uy), od.uy, 0.0, 2 * tol_uy)) << "k=" << k;
    // AND the attitude references: the heading-frame components a = R(psi) (ux, uy) add
    // 4u (|ux| + |uy|) (sin, cos of 1 ulp, product, sum); asin divides by cos(phi_d) and
    // adds 1 ulp; theta_d's argument a_fwd / cos(phi_d) adds phi_d's error times tan(phi_d)
    // and 3u. A saturated component is asin(sin(limit) rounded to T): u tan(limit) + 2u.
    const double phi = od.attitude_cmd[0], th = od.attitude_cmd[1];
    const double lim = cfg.attitude_limit_rad;
    const double tol_a = tol_ux + tol_uy + 4 * u * (std::abs(od.ux) + std::abs(od.uy));
    const bool sat_phi = std::abs(std::abs(phi) - lim) < 1e-12;
    const bool sat_th = std::abs(std::abs(th) - lim) < 1e-12;
    const double tol_phi = sat_phi ? u * std::tan(lim) + 2 * u * lim
                                   : tol_a / std::cos(phi) + 2 * u * std::abs(phi);
    const double tol_th =
        sat_th ? u * std::tan(lim) + 2 * u * lim
               : (tol_a + std::abs(std::sin(th)) * (std::abs(std::sin(phi)) * tol_phi + 3 * u)) /
                         (std::cos(phi) * std::cos(th)) + 2 * u * std::abs(th);
    EXPECT_TRUE(CompareNear(static_cast<double>(ot.attitude_cmd[0]), phi, 0.0, 2 * tol_phi)) << "k=" << k;
    EXPECT_TRUE(CompareNear(static_cast<double>(ot.attitude_cmd[1]), th, 0.0, 2 * tol_th)) << "k=" << k;
    worst_abs_att = std::max({worst_abs_att, std::abs(ot.attitude_cmd[0] - phi), std::abs(ot.attitude_cmd[1] - th)});
  }
  // (a run where no reference saturates, or all do, tests half the cases)
  EXPECT_GT(saturated, 10);
  EXPECT_LT(saturated, 990);
  std::cout << "[ measured ] float vs double controller: worst relative error u1 " << worst_rel_u1
            << ", moments " << worst_rel_m << ", worst attitude ref error " << worst_abs_att
            << " rad; " << saturated << "/1000 with saturated references\n";
}

TEST(BlfControllerAppliedInputTest, AchievedWrenchReplacesTheObserversKnownInput) {
  // GIVEN a tilted measured attitude and the controller's output there
  const BlfController<double> ctrl(MakeConfig());
  Measurement<double> y{};
  y[0] = 9.9;
  y[2] = 0.2;
  y[6] = 0.1;
  y[8] = -0.05;
  y[10] = 0.3;
  Reference<double> ref;
  ref.pos = {10.0, 0.0, 0.0};
  const auto state = ctrl.InitialState(y, ref);
  const ControllerOutput<double> out = ctrl.CalcOutput(y, ref, state);
  // WHEN the allocation reports that it produced exactly the commands (thrust along -z_b)
  ControllerOutput<double> same = out;
  ctrl.SetAppliedInput(y, {0.0, 0.0, -out.u1_N}, out.moment_Nm, &same);
  // THEN the observers' known input is what CalcOutput assumed (same formulas, up to the
  // rounding of the rotation: a few ulps of g)
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(CompareNear(same.v_applied[i], out.v_applied[i], 0.0, 64 * Tolerance<double>::Rel(1) * 9.8)) << i;
  }
  // AND a side force of the rotors (a canted rear rotor: +12 N along y_b) appears in the y
  // channel's known input as 12 N / m rotated by the attitude, a moment shortfall in the
  // attitude channels as moment / J
  ControllerOutput<double> side = out;
  const std::array<double, 3> m_short{out.moment_Nm[0] - 1.0, out.moment_Nm[1], out.moment_Nm[2]};
  ctrl.SetAppliedInput(y, {0.0, 12.0, -out.u1_N}, m_short, &side);
  const double m = MakeConfig().mass_kg;
  const double east_per_fy = std::sin(0.1) * std::sin(-0.05) * std::sin(0.3) + std::cos(0.1) * std::cos(0.3);
  EXPECT_TRUE(CompareNear(side.v_applied[2] - out.v_applied[2], 12.0 * east_per_fy / m, 1e-12, 1e-12));
  EXPECT_TRUE(CompareNear(side.v_applied[3] - out.v_applied[3], -1.0 / MakeConfig().inertia_kg_m2[0], 1e-12, 1e-12));
}

// ---- Every scalar of the list (double, float, interval, MPFR) vs the double reference ----

/// A flight state: measurement, reference and controller state.
template <typename U>
struct Flight {
  Measurement<U> y{};
  Reference<U> ref{};
  ControllerState<U> st{};
};

/// Seeded random flight k in the range of BlfControllerScalarTest (position errors up to
/// 0.6 kb, attitude errors up to 0.9 kb, filter states within 0.2 of alpha, |dhat| <= 1: no
/// thrust limit or floor), every value drawn in double and rounded to T, held as U: U = T
/// for the controller under test, U = double for the reference, the same numbers.
template <typename U, typename T>
Flight<U> DrawFlight(const ControllerConfig& cfg, std::uint64_t k) {
  using ::tricert::testing::FromDouble;
  using ::tricert::testing::ToDouble;
  const CounterRng rng(79, 5);
  std::uint64_t n = 0;
  auto uni = [&](double lo, double hi) {
    const double v = lo + (hi - lo) * rng.Uniform(16 * k + n / 4, n % 4);
    ++n;
    return v;
  };
  auto q = [](double v) { return ToDouble(FromDouble<T>(v)); };  // the value T holds
  double y[12], pos[3], pos_dot[3];
  const double yaw = q(uni(-3, 3));
  for (int i = 0; i < 3; ++i) {
    pos[i] = q(i == 0 ? uni(5, 15) : uni(-5, 5));
    pos_dot[i] = q(uni(-1, 1));
    y[2 * i] = q(pos[i] + uni(-0.6, 0.6) * cfg.channels[i].kb);
    y[2 * i + 1] = q(uni(-0.5, 0.5));
  }
  double fq[3], fqd[3];
  for (int i = 0; i < 3; ++i) {
    fq[i] = q(i == 2 ? yaw + uni(-0.2, 0.2) : uni(-0.3, 0.3));
    fqd[i] = q(uni(-1, 1));
    y[6 + 2 * i] = q(fq[i] + uni(-0.9, 0.9) * (1 - 1e-6) * cfg.channels[3 + i].kb);
    y[7 + 2 * i] = q(uni(-1, 1));
  }
  Flight<U> f;
  for (int i = 0; i < 12; ++i) f.y[i] = FromDouble<U>(y[i]);
  f.ref.yaw = FromDouble<U>(yaw);
  for (int i = 0; i < 3; ++i) {
    f.ref.pos[i] = FromDouble<U>(pos[i]);
    f.ref.pos_dot[i] = FromDouble<U>(pos_dot[i]);
    f.st.attitude_filter[i] = {FromDouble<U>(fq[i]), FromDouble<U>(fqd[i])};
  }
  for (int i = 0; i < 6; ++i) {
    const int m = i < 3 ? 2 * i : 6 + 2 * (i - 3);
    const double r = i < 3 ? pos[i] : fq[i - 3], r_dot = i < 3 ? pos_dot[i] : fqd[i - 3];
    const double alpha = r_dot - cfg.channels[i].gains.c_a * (y[m] - r);
    f.st.channel[i].xc = FromDouble<U>(q(alpha + uni(-0.2, 0.2)));
    f.st.channel[i].p = FromDouble<U>(q(uni(-1, 1) - cfg.channels[i].gains.l * y[m + 1]));
  }
  return f;
}

/// Calls check(name, value_T, value_double) for every output field the plant and the
/// observers use, and every state the step advanced.
template <typename T, typename Check>
void ForEachStepField(const ControllerOutput<T>& ot, const ControllerState<T>& st,
                      const ControllerOutput<double>& od, const ControllerState<double>& sd,
                      Check check) {
  check("u1", ot.u1_N, od.u1_N);
  check("ux", ot.ux, od.ux);
  check("uy", ot.uy, od.uy);
  for (int i = 0; i < 3; ++i) {
    check("moment", ot.moment_Nm[i], od.moment_Nm[i]);
    check("attitude_cmd", ot.attitude_cmd[i], od.attitude_cmd[i]);
    check("filter q", st.attitude_filter[i].q, sd.attitude_filter[i].q);
    check("filter q'", st.attitude_filter[i].q_dot, sd.attitude_filter[i].q_dot);
  }
  for (int i = 0; i < 6; ++i) {
    check("v", ot.channel[i].v, od.channel[i].v);
    check("v_applied", ot.v_applied[i], od.v_applied[i]);
    check("xc", st.channel[i].xc, sd.channel[i].xc);
    check("p", st.channel[i].p, sd.channel[i].p);
  }
}

template <typename T>
class BlfControllerEveryScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(BlfControllerEveryScalarTest, ::tricert::testing::ControllerScalars);

TYPED_TEST(BlfControllerEveryScalarTest, StepMatchesDoubleReferenceWithinTheTypesTolerance) {
  using T = TypeParam;
  // GIVEN the shipped configuration and 300 seeded flights, the same numbers in T and double
  const ControllerConfig cfg = MakeConfig();
  const BlfController<T> ctrl_t(cfg);
  const BlfController<double> ctrl_d(cfg);
  const T dt = T(0.01);
  for (std::uint64_t k = 0; k < 300; ++k) {
    Flight<T> ft = DrawFlight<T, T>(cfg, k);
    Flight<double> fd = DrawFlight<double, T>(cfg, k);
    // WHEN both take one sampled step
    const auto ot = ctrl_t.Step(dt, ft.y, ft.ref, &ft.st);
    const auto od = ctrl_d.Step(0.01, fd.y, fd.ref, &fd.st);
    // THEN every branch went the same way (no comparison was undecided)...
    ASSERT_EQ(ot.status, od.status) << "k=" << k;
    // ...and every field agrees within 2048 epsilons of the coarser type, relative to
    // 1 + |value| (the worst first-order bound of BlfControllerScalarTest, ~1100 unit
    // roundoffs of the terms of v times the thrust's m / cos, is below that at this range)
    ForEachStepField(ot, ft.st, od, fd.st, [&](const char* name, const T& a, double b) {
      EXPECT_TRUE(CompareNear(a, b, 0.0, Tolerance<T>::VsDouble(2048) * (1 + std::abs(b))))
          << "k=" << k << " " << name;
    });
  }
}

#if defined(TRICERT_EXTENDED_SCALARS)

// ---- A step on an interval box encloses the double step at every point of the box ----

/// The box of half-width r around every measurement and controller state of f (the
/// reference a point).
Flight<Interval> Box(const Flight<double>& f, double r) {
  Flight<Interval> b;
  for (int i = 0; i < 12; ++i) b.y[i] = Interval(f.y[i] - r, f.y[i] + r);
  b.ref.yaw = Interval(f.ref.yaw);
  for (int i = 0; i < 3; ++i) {
    b.ref.pos[i] = Interval(f.ref.pos[i]);
    b.ref.pos_dot[i] = Interval(f.ref.pos_dot[i]);
    b.st.attitude_filter[i] = {Interval(f.st.attitude_filter[i].q - r, f.st.attitude_filter[i].q + r),
                               Interval(f.st.attitude_filter[i].q_dot - r, f.st.attitude_filter[i].q_dot + r)};
  }
  for (int i = 0; i < 6; ++i) {
    b.st.channel[i] = {Interval(f.st.channel[i].xc - r, f.st.channel[i].xc + r),
                       Interval(f.st.channel[i].p - r, f.st.channel[i].p + r)};
  }
  return b;
}

/// Point j of the box: every boxed value moved by r (2 U - 1), U seeded.
Flight<double> PointIn(const Flight<double>& f, double r, std::uint64_t j) {
  const CounterRng rng(80, 1);
  std::uint64_t n = 0;
  auto at = [&](double c) {
    const double v = c + r * (2 * rng.Uniform(16 * j + n / 4, n % 4) - 1);
    ++n;
    return std::clamp(v, c - r, c + r);  // (the box's ends are the rounded c -+ r)
  };
  Flight<double> p = f;
  for (double& v : p.y) v = at(v);
  for (auto& a : p.st.attitude_filter) a = {at(a.q), at(a.q_dot)};
  for (auto& c : p.st.channel) c = {at(c.xc), at(c.p)};
  return p;
}

/// The double value lies in the enclosure, up to the double's own rounding (64 ulps of it:
/// the enclosure is of the exact value; a value constant over the box is a point).
::testing::AssertionResult Encloses(const Interval& box, double v) {
  const double slack = 64 * Epsilon<double>() * (1 + std::abs(v));
  if (box.lower() - slack <= v && v <= box.upper() + slack) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << std::setprecision(17) << v << " not in [" << box.lower()
                                       << ", " << box.upper() << "]";
}

TEST(BlfControllerIntervalTest, StepOnABoxEnclosesTheDoubleStepAtAThousandPoints) {
  // GIVEN a seeded flight whose step is well inside every limit (status 0 in double), and
  // the box of half-width 1e-4 (m, m/s, rad, rad/s) around its measurement and states
  const ControllerConfig cfg = MakeConfig();
  const BlfController<Interval> ctrl_i(cfg);
  const BlfController<double> ctrl_d(cfg);
  std::uint64_t k = 0;
  for (;; ++k) {
    Flight<double> f = DrawFlight<double, double>(cfg, k);
    if (ctrl_d.CalcOutput(f.y, f.ref, f.st).status == kStatusOk) break;
  }
  const Flight<double> centre = DrawFlight<double, double>(cfg, k);
  const double r = 1e-4;
  Flight<Interval> box = Box(centre, r);
  ScalarTraits<Interval>::SetUndecided(false);
  // WHEN the interval controller steps the box
  const ControllerOutput<Interval> ob = ctrl_i.Step(Interval(0.01), box.y, box.ref, &box.st);
  // THEN it decided every comparison over the whole box
  ASSERT_EQ(ob.status, kStatusOk) << "k=" << k;
  EXPECT_FALSE(ScalarTraits<Interval>::Undecided());
  // AND at 1000 seeded points of the box the double step's every field lies in the
  // enclosure, with the same status
  double widest = 0;
  for (std::uint64_t j = 0; j < 1000; ++j) {
    Flight<double> p = PointIn(centre, r, j);
    const ControllerOutput<double> od = ctrl_d.Step(0.01, p.y, p.ref, &p.st);
    ASSERT_EQ(od.status, ob.status) << "j=" << j;
    ForEachStepField(ob, box.st, od, p.st, [&](const char* name, const Interval& a, double b) {
      EXPECT_TRUE(Encloses(a, b)) << "j=" << j << " " << name;
      widest = std::max(widest, a.upper() - a.lower());
    });
  }
  // AND the enclosure is useful, not [-inf, inf] (measured widest: see the output)
  EXPECT_LT(widest, 1.0);
  std::cout << "[ measured ] widest enclosure over a 1e-4 box: " << widest << "\n";
}

TEST(BlfControllerIntervalTest, UndecidedBoxSetsTheStatusBitAndDoesNotCrash) {
  // GIVEN hover at the reference, except the altitude error at the barrier clamp (0.95 kb)
  // and a box of +-0.01 m around it: the clamp holds at some points of the box, not others
  const ControllerConfig cfg = MakeConfig();
  const double kb = cfg.channels[0].kb;
  Measurement<double> y = HoverMeasurement<double>();
  const Reference<double> ref = HoverReference<double>();
  y[0] = 10.0 + 0.95 * kb;
  const BlfController<double> ctrl_d(cfg);
  const ControllerState<double> sd = ctrl_d.InitialState(y, ref);
  Measurement<Interval> yb;
  for (int i = 0; i < 12; ++i) yb[i] = Interval(y[i]);
  yb[0] = Interval(y[0] - 0.01, y[0] + 0.01);
  Reference<Interval> rb;
  rb.pos = {Interval(10), Interval(0), Interval(0)};
  const BlfController<Interval> ctrl_i(cfg);
  ControllerState<Interval> sb = ctrl_i.InitialState(yb, rb);
  ScalarTraits<Interval>::SetUndecided(false);
  // WHEN the interval controller steps the box (noexcept: an undecided comparison must
  // neither throw nor terminate)
  const ControllerOutput<Interval> ob = ctrl_i.Step(Interval(0.01), yb, rb, &sb);
  // THEN the step returned, with the undecided bit and the clamp bit it may have needed
  EXPECT_NE(ob.status & kUndecidedComparison, 0u);
  EXPECT_NE(ob.status & kBarrierClamped, 0u);
  // AND the sticky flag stays raised for the caller
  EXPECT_TRUE(ScalarTraits<Interval>::Undecided());
  ScalarTraits<Interval>::SetUndecided(false);
  // AND the double step really decides differently on the two sides of the clamp
  Measurement<double> lo = y, hi = y;
  lo[0] -= 0.005;
  hi[0] += 0.005;
  EXPECT_EQ(ctrl_d.CalcOutput(lo, ref, sd).status & kBarrierClamped, 0u);
  EXPECT_NE(ctrl_d.CalcOutput(hi, ref, sd).status & kBarrierClamped, 0u);
  // AND the double and float steps never set the bit
  EXPECT_EQ(ctrl_d.CalcOutput(hi, ref, sd).status & kUndecidedComparison, 0u);
}

#endif  // TRICERT_EXTENDED_SCALARS

}  // namespace
}  // namespace tricert::controller
