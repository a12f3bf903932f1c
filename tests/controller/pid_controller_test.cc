// Tests of controller/pid_controller.h: the cascaded PID baseline (doc 01 s6).
// Sign conventions (doc 01 s1): NED, h = -z, positive pitch nose up, positive roll right
// wing down; ux = -(cos(phi) sin(theta) cos(psi) + sin(phi) sin(psi)),
// uy = -(cos(phi) sin(theta) sin(psi) - sin(phi) cos(psi)).
//
// The closed-loop tests fly model::ControlPlant with a fixed-step RK4 written here (1 ms)
// and the controller sampled at 100 Hz (Step, output held), as the firmware would run it.

#include "controller/pid_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <new>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/status.h"
#include "model/control_plant.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

// The step allocates nothing (doc 00): this program counts the global operator new, as
// tests/controller/no_heap_test.cc does for the BLF controller.
#include "tests/common/allocation_counter.h"

using tricert::testing::g_allocations;

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kMass = 9.0, kG = 9.8;
constexpr std::array<double, 3> kJ{2.1653, 2.5376, 0.6027};

/// The vehicle side of the paper's Case 1 (doc 01 s6-7): the BLF's ControllerConfig with
/// its defaults (attitude limit 0.4 rad, thrust 0..225 N).
ControllerConfig MakeVehicle() {
  ControllerConfig c;
  c.mass_kg = kMass;
  c.gravity_m_s2 = kG;
  c.inertia_kg_m2 = kJ;
  return c;
}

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
template <typename T>
ControllerOutput<T> OutputAt(const PidController<T>& ctrl, const Measurement<T>& y,
                             const Reference<T>& ref) {
  return ctrl.CalcOutput(y, ref, ctrl.InitialState(y, ref));
}

// The step and the continuous form never throw (doc 00), for every scalar; the state is a
// plain struct of T that the simulator can keep as a flat array of ODE states.
template <typename T>
constexpr bool kStepIsNoexcept =
    noexcept(std::declval<const PidController<T>&>().Step(
        std::declval<const T&>(), std::declval<const Measurement<T>&>(),
        std::declval<const Reference<T>&>(), std::declval<PidState<T>*>())) &&
    noexcept(std::declval<const PidController<T>&>().CalcOutput(
        std::declval<const Measurement<T>&>(), std::declval<const Reference<T>&>(),
        std::declval<const PidState<T>&>())) &&
    noexcept(std::declval<const PidController<T>&>().CalcStateDerivative(
        std::declval<const ControllerOutput<T>&>(), std::declval<const PidState<T>&>())) &&
    noexcept(std::declval<const PidController<T>&>().InitialState(
        std::declval<const Measurement<T>&>(), std::declval<const Reference<T>&>()));
static_assert(kStepIsNoexcept<double>);
static_assert(kStepIsNoexcept<float>);
static_assert(std::is_trivially_copyable_v<PidState<double>>);
static_assert(sizeof(PidState<double>) == 15 * sizeof(double));
static_assert(sizeof(PidState<float>) == 15 * sizeof(float));
// The PID's bits do not collide with the shared ones of controller/status.h.
constexpr std::uint32_t kPidBits = std::uint32_t{kPidVelocityLimited} | std::uint32_t{kPidAccelLimited} |
                                   std::uint32_t{kPidRateLimited} | std::uint32_t{kPidIntegratorHeld};
constexpr std::uint32_t kSharedBits = std::uint32_t{kBarrierClamped} | std::uint32_t{kBarrierCrossed} |
                                      std::uint32_t{kAttitudeRefSaturated} | std::uint32_t{kThrustSaturated} |
                                      std::uint32_t{kMomentSaturated} | std::uint32_t{kTiltGuard} |
                                      std::uint32_t{kThrustFloor};
static_assert((kPidBits & kSharedBits) == 0);

/// Bits that switch the law (a limit or an anti-windup hold engaged).
constexpr std::uint32_t kSwitches = std::uint32_t{kPidIntegratorHeld} | std::uint32_t{kPidRateLimited} |
                                    std::uint32_t{kPidVelocityLimited} | std::uint32_t{kPidAccelLimited} |
                                    std::uint32_t{kAttitudeRefSaturated};

// ---- Tests over every scalar ----

template <typename T>
class PidControllerAllScalarsTest : public ::testing::Test {};
TYPED_TEST_SUITE(PidControllerAllScalarsTest, ::tricert::testing::FlightScalars);

TYPED_TEST(PidControllerAllScalarsTest, HoverAtReferenceGivesWeightAndNoMoments) {
  using T = TypeParam;
  // GIVEN hover exactly at the reference, heading 0.3 rad, controller initialised there
  const PidController<T> ctrl(PidGains{}, MakeVehicle());
  const auto out = OutputAt(ctrl, HoverMeasurement<T>(T(0.3)), HoverReference<T>(T(0.3)));
  // THEN u1 = m (g + 0) / 1 (rounding of m, g and the product: 2 eps) and nothing else
  EXPECT_TRUE(CompareNear(static_cast<double>(out.u1_N), kMass * kG, Tolerance<T>::Rel(2), 0.0));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out.moment_Nm[i], T(0)) << i;
  EXPECT_EQ(out.ux, T(0));
  EXPECT_EQ(out.uy, T(0));
  EXPECT_EQ(out.attitude_cmd[0], T(0));
  EXPECT_EQ(out.attitude_cmd[1], T(0));
  EXPECT_EQ(out.attitude_cmd[2], T(0.3));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out.channel[i].e1, T(0)) << i;
  EXPECT_EQ(out.status, kStatusOk);
}

TYPED_TEST(PidControllerAllScalarsTest, StepIsCalcOutputPlusForwardEuler) {
  using T = TypeParam;
  // GIVEN a state off the reference with non-zero integrator and filter states
  PidGains gains;
  gains.vel_d_z = 0.1;
  gains.rate_d = {0.02, 0.02, 0.01};
  const PidController<T> ctrl(gains, MakeVehicle());
  Measurement<T> y{};
  const T vals[12] = {T(9.8), T(0.1), T(0.3), T(-0.2), T(-0.2), T(0.05),
                      T(0.05), T(0.2), T(-0.04), T(-0.1), T(0.1), T(0.02)};
  std::copy(vals, vals + 12, y.begin());
  Reference<T> ref = HoverReference<T>(T(0.05));
  ref.pos_dot = {T(0.1), T(0.2), T(-0.1)};
  PidState<T> s0 = ctrl.InitialState(y, ref);
  for (int i = 0; i < 3; ++i) {
    s0.vel_integral[i] = T(0.1) * T(i + 1);
    s0.vel_filter[i] += T(0.05);
    s0.ref_vel_filter[i] -= T(0.02);
    s0.rate_integral[i] = T(-0.2) * T(i + 1);
    s0.rate_filter[i] -= T(0.03);
  }
  const T dt = T(0.01);
  // WHEN one sample is stepped
  PidState<T> s1 = s0;
  const auto out_step = ctrl.Step(dt, y, ref, &s1);
  // THEN the output is CalcOutput's and the states moved by dt times CalcStateDerivative,
  // bit for bit (the same operations in the same order)
  const auto out = ctrl.CalcOutput(y, ref, s0);
  const auto d = ctrl.CalcStateDerivative(out, s0);
  EXPECT_EQ(out_step.u1_N, out.u1_N);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out_step.moment_Nm[i], out.moment_Nm[i]);
  EXPECT_EQ(out_step.status, out.status);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s1.vel_integral[i], s0.vel_integral[i] + dt * d.vel_integral[i]) << i;
    EXPECT_EQ(s1.vel_filter[i], s0.vel_filter[i] + dt * d.vel_filter[i]) << i;
    EXPECT_EQ(s1.ref_vel_filter[i], s0.ref_vel_filter[i] + dt * d.ref_vel_filter[i]) << i;
    EXPECT_EQ(s1.rate_integral[i], s0.rate_integral[i] + dt * d.rate_integral[i]) << i;
    EXPECT_EQ(s1.rate_filter[i], s0.rate_filter[i] + dt * d.rate_filter[i]) << i;
    // AND every state actually moved (the test is not vacuous)
    EXPECT_NE(d.vel_integral[i], T(0)) << i;
    EXPECT_NE(d.rate_integral[i], T(0)) << i;
    EXPECT_NE(d.vel_filter[i], T(0)) << i;
    EXPECT_NE(d.rate_filter[i], T(0)) << i;
    EXPECT_NE(d.ref_vel_filter[i], T(0)) << i;
  }
}

template <typename T>
class PidControllerEveryScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(PidControllerEveryScalarTest, ::tricert::testing::ControllerScalars);

TYPED_TEST(PidControllerEveryScalarTest, MatchesTheDoubleReference) {
  using T = TypeParam;
  using ::tricert::testing::FromDouble;
  // GIVEN 100 seeded random states, references and controller states (unsaturated range)
  const PidController<T> ctrl_t(PidGains{}, MakeVehicle());
  const PidController<double> ctrl_d(PidGains{}, MakeVehicle());
  const CounterRng rng(7, 0);
  auto u = [&](std::uint64_t k, std::uint64_t j, double a) { return a * (2 * rng.Uniform(k, j) - 1); };
  for (std::uint64_t k = 0; k < 100; ++k) {
    Measurement<double> yd{};
    for (int i = 0; i < 12; ++i) yd[i] = u(k, i, i < 6 ? 0.3 : 0.1);
    yd[0] += 10.0;
    Reference<double> rd = HoverReference<double>(u(k, 12, 0.5));
    rd.pos_dot = {u(k, 13, 0.3), u(k, 14, 0.3), u(k, 15, 0.3)};
    PidState<double> sd = ctrl_d.InitialState(yd, rd);
    for (int i = 0; i < 3; ++i) {
      sd.vel_integral[i] = u(k, 16 + i, 0.5);
      sd.rate_integral[i] = u(k, 19 + i, 0.5);
    }
    Measurement<T> yt{};
    for (int i = 0; i < 12; ++i) yt[i] = FromDouble<T>(yd[i]);
    Reference<T> rt;
    for (int i = 0; i < 3; ++i) {
      rt.pos[i] = FromDouble<T>(rd.pos[i]);
      rt.pos_dot[i] = FromDouble<T>(rd.pos_dot[i]);
    }
    rt.yaw = FromDouble<T>(rd.yaw);
    PidState<T> st = ctrl_t.InitialState(yt, rt);
    for (int i = 0; i < 3; ++i) {
      st.vel_integral[i] = FromDouble<T>(sd.vel_integral[i]);
      st.rate_integral[i] = FromDouble<T>(sd.rate_integral[i]);
    }
    // WHEN both compute the output
    const auto ot = ctrl_t.CalcOutput(yt, rt, st);
    const auto od = ctrl_d.CalcOutput(yd, rd, sd);
    // THEN they agree within T's rounding of the inputs, amplified by the loop gains: the
    // moment is J (rate_p att_p) ~ 2.5 * 100 = 250 times an input of size ~1 (so 1000 eps
    // absolute); the thrust ~ 88 N, 200 eps of it. (Skipped where a limit or a hold flips
    // between the two: the comparison is then not a rounding question.)
    // (Tolerances in epsilons of the coarser of T and double: MPFR differs from the
    // reference by the reference's rounding; an interval's ends each by up to its width.)
    // No comparison is undecided at a point.
    EXPECT_EQ(ot.status & kUndecidedComparison, 0u) << k;
    if ((ot.status | od.status) & kSwitches) continue;
    EXPECT_TRUE(CompareNear(ot.u1_N, od.u1_N, Tolerance<T>::VsDouble(200), 0.0)) << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(ot.moment_Nm[i], od.moment_Nm[i], 0.0, Tolerance<T>::VsDouble(1000)))
          << k << " axis " << i;
      EXPECT_TRUE(CompareNear(ot.attitude_cmd[i], od.attitude_cmd[i], 0.0, Tolerance<T>::VsDouble(100)))
          << k << " axis " << i;
    }
    // AND the sampled advance of the integrators and filters (Step = CalcOutput + Advance)
    PidState<T> st1 = st;
    PidState<double> sd1 = sd;
    ctrl_t.Advance(FromDouble<T>(0.01), ot, &st1);
    ctrl_d.Advance(0.01, od, &sd1);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(st1.vel_integral[i], sd1.vel_integral[i], 0.0, Tolerance<T>::VsDouble(100))) << k;
      EXPECT_TRUE(CompareNear(st1.rate_integral[i], sd1.rate_integral[i], 0.0, Tolerance<T>::VsDouble(100))) << k;
      EXPECT_TRUE(CompareNear(st1.rate_filter[i], sd1.rate_filter[i], 0.0, Tolerance<T>::VsDouble(100))) << k;
    }
  }
}

TYPED_TEST(PidControllerAllScalarsTest, StepAndContinuousFormAllocateNothing) {
  using T = TypeParam;
  // GIVEN a controller built on the host (construction may allocate; the step may not)
  PidGains gains;
  gains.rate_d = {0.02, 0.02, 0.02};
  const PidController<T> ctrl(gains, MakeVehicle());
  Measurement<T> y = HoverMeasurement<T>();
  y[2] = T(0.3);
  y[6] = T(0.05);
  Reference<T> ref = HoverReference<T>();
  ref.pos_dot = {T(0), T(1), T(0)};
  auto state = ctrl.InitialState(y, ref);
  // WHEN the sampled step and the continuous form run many times
  const long before = g_allocations.load();
  T sink(0);
  for (int k = 0; k < 1000; ++k) {
    y[2] += T(0.0001);
    const auto out = ctrl.Step(T(0.01), y, ref, &state);
    const auto d = ctrl.CalcStateDerivative(ctrl.CalcOutput(y, ref, state), state);
    sink += out.u1_N + d.vel_integral[1];
  }
  // THEN not one allocation happened
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// ---- Double-only behaviour ----

TEST(PidControllerTest, DefaultGainsValidate) {
  // GIVEN the shipped defaults WHEN validated THEN they pass
  EXPECT_NO_THROW(ValidateOrThrow(PidGains{}, "pid"));
}

TEST(PidControllerTest, ValidateNamesFieldValueAndRange) {
  // GIVEN one bad field at a time WHEN validated THEN the message names the path, the
  // value and the accepted range (as controller/gains.cc does)
  auto msg = [](PidGains g) {
    try {
      ValidateOrThrow(g, "pid");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PidGains g;
  g.vel_p_xy = 0.0;
  EXPECT_EQ(msg(g), "pid.vel_p_xy = 0 1/s: expected a value > 0 1/s");
  g = PidGains{};
  g.vel_i_z = -1.0;
  EXPECT_EQ(msg(g), "pid.vel_i_z = -1 1/s^2: expected a value >= 0 1/s^2");
  g = PidGains{};
  g.rate_p[2] = -3.0;
  EXPECT_EQ(msg(g), "pid.rate_p.yaw = -3 1/s: expected a value > 0 1/s");
  g = PidGains{};
  g.accel_ff_gain = 1.5;
  EXPECT_EQ(msg(g), "pid.accel_ff_gain = 1.5: expected a value in [0, 1]");
  g = PidGains{};
  g.accel_max_down_m_s2 = 9.8;
  EXPECT_EQ(msg(g), "pid.accel_max_down_m_s2 = 9.8 m/s^2: expected a value in (0, 9.8) m/s^2 (bound: gravity_m_s2)");
  g = PidGains{};
  g.rate_d_filter_tau_s = 0.0;
  EXPECT_EQ(msg(g), "pid.rate_d_filter_tau_s = 0 s: expected a value > 0 s");
  g = PidGains{};
  g.rate_integrator_limit_rad_s2[1] = -0.5;
  EXPECT_EQ(msg(g), "pid.rate_integrator_limit_rad_s2.pitch = -0.5 rad/s^2: expected a value >= 0 rad/s^2");
}

TEST(PidControllerTest, PositionErrorsGiveTheRightSigns) {
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  const auto ref = HoverReference<double>();
  {
    // GIVEN the vehicle 0.2 m south of its reference, heading north
    auto y = HoverMeasurement<double>();
    y[2] = -0.2;
    const auto out = OutputAt(ctrl, y, ref);
    // THEN it asks for a northward velocity and pitches nose down, without roll
    EXPECT_GT(out.channel[1].alpha, 0.0);
    EXPECT_GT(out.ux, 0.0);
    EXPECT_LT(out.attitude_cmd[1], 0.0);
    EXPECT_EQ(out.attitude_cmd[0], 0.0);
    // AND the tracking error is x - x_d, as the barrier monitor reads it
    EXPECT_EQ(out.channel[1].e1, -0.2);
    EXPECT_EQ(out.input[1].r, 0.0);
  }
  {
    // GIVEN 0.2 m west of the reference THEN it rolls right (phi_d > 0), no pitch
    auto y = HoverMeasurement<double>();
    y[4] = -0.2;
    const auto out = OutputAt(ctrl, y, ref);
    EXPECT_GT(out.uy, 0.0);
    EXPECT_GT(out.attitude_cmd[0], 0.0);
    EXPECT_EQ(out.attitude_cmd[1], 0.0);
  }
  {
    // GIVEN heading east (psi = pi/2) and 0.2 m south THEN north is to the left: roll left
    auto y = HoverMeasurement<double>(std::numbers::pi / 2);
    y[2] = -0.2;
    const auto out = OutputAt(ctrl, y, HoverReference<double>(std::numbers::pi / 2));
    EXPECT_LT(out.attitude_cmd[0], 0.0);
    EXPECT_TRUE(CompareNear(out.attitude_cmd[1], 0.0, 0.0, Tolerance<double>::Rel(4)));
  }
  {
    // GIVEN 0.1 m below the altitude reference THEN the thrust exceeds the weight, and
    // 0.1 m above it is below
    auto y = HoverMeasurement<double>();
    y[0] = 9.9;
    EXPECT_GT(OutputAt(ctrl, y, ref).u1_N, kMass * kG);
    y[0] = 10.1;
    EXPECT_LT(OutputAt(ctrl, y, ref).u1_N, kMass * kG);
  }
  {
    // GIVEN rolled 0.1 rad right of the (level) reference THEN a negative roll moment, and
    // pitched 0.1 rad nose up THEN a negative pitch moment; yaw 0.1 right THEN negative Mz
    auto y = HoverMeasurement<double>();
    y[6] = 0.1;
    y[8] = 0.1;
    y[10] = 0.1;
    const auto out = OutputAt(ctrl, y, ref);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(out.moment_Nm[i], 0.0) << i;
      EXPECT_TRUE(CompareNear(out.channel[3 + i].e1, 0.1, Tolerance<double>::Rel(2), 0.0)) << i;
    }
  }
}

TEST(PidControllerTest, LoopsComposeAsDocumented) {
  // GIVEN a level vehicle, heading 0, off the reference in x by -0.1 m, moving at 0.05 m/s,
  // with a velocity integrator of 0.02 m/s^2 and a velocity D filter state 0.01 below v
  PidGains g;
  const PidController<double> ctrl(g, MakeVehicle());
  auto y = HoverMeasurement<double>();
  y[2] = -0.1;
  y[3] = 0.05;
  const auto ref = HoverReference<double>();
  auto s = ctrl.InitialState(y, ref);
  s.vel_integral[1] = 0.02;
  s.vel_filter[1] = 0.04;
  // WHEN the output is computed
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN v_sp = Kp (x_d - x), a_x = Kv (v_sp - v) + I - Kd (v - z)/tau
  const double v_sp = g.pos_p_xy * 0.1;
  const double a_x = g.vel_p_xy * (v_sp - 0.05) + 0.02 - g.vel_d_xy * 0.01 / g.vel_d_filter_tau_s;
  EXPECT_TRUE(CompareNear(out.channel[1].alpha, v_sp, Tolerance<double>::Rel(2), 0.0));
  EXPECT_TRUE(CompareNear(out.channel[1].e2, 0.05 - v_sp, Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(out.channel[1].v, a_x, Tolerance<double>::Rel(16), 0.0));
  // AND the thrust direction is that of (a_x, 0, g) with theta_d = -asin(ux) at psi_d = 0
  const double ux = a_x / std::hypot(a_x, kG);
  EXPECT_TRUE(CompareNear(out.ux, ux, Tolerance<double>::Rel(16), 0.0));
  EXPECT_TRUE(CompareNear(out.attitude_cmd[1], -std::asin(ux), Tolerance<double>::Rel(16), 0.0));
  // AND the pitch loop: rate_sp = Kp_att (theta_d - 0), M = Jy Kp_rate (rate_sp - 0)
  const double w_sp = g.att_p[1] * out.attitude_cmd[1];
  EXPECT_TRUE(CompareNear(out.channel[4].alpha, w_sp, Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(out.moment_Nm[1], kJ[1] * g.rate_p[1] * w_sp, Tolerance<double>::Rel(8), 0.0));
  // AND the derivative feeds the integrator with v_sp - v (unsaturated) and the filter
  // with (v - z)/tau
  const auto d = ctrl.CalcStateDerivative(out, s);
  EXPECT_TRUE(CompareNear(d.vel_integral[1], g.vel_i_xy * (v_sp - 0.05), Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(d.vel_filter[1], 0.01 / g.vel_d_filter_tau_s, Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(d.rate_integral[1], g.rate_i[1] * w_sp, Tolerance<double>::Rel(4), 0.0));
}

TEST(PidControllerTest, HoverFeedForwardCompensatesTheTilt) {
  // GIVEN the vehicle at its position reference, at rest, but rolled 0.2 rad and pitched
  // -0.15 rad (the attitude loop will level it)
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  auto y = HoverMeasurement<double>();
  y[6] = 0.2;
  y[8] = -0.15;
  const auto out = OutputAt(ctrl, y, HoverReference<double>());
  // THEN u1 = m g / (cos(phi) cos(theta)): the vertical thrust carries the weight
  EXPECT_TRUE(CompareNear(out.u1_N, kMass * kG / (std::cos(0.2) * std::cos(-0.15)),
                          Tolerance<double>::Rel(8), 0.0));
  // AND the vertical input term as applied is zero (a few g-sized roundings)
  EXPECT_TRUE(CompareNear(out.v_applied[0], 0.0, 0.0, Tolerance<double>::Rel(8) * kG));
}

TEST(PidControllerTest, VelocityAndAccelerationLimitsSetTheirBits) {
  const PidGains g;
  const PidController<double> ctrl(g, MakeVehicle());
  // GIVEN 10 m off in x and y (v_sp would be 13 m/s)
  auto y = HoverMeasurement<double>();
  y[2] = -10.0;
  y[4] = -10.0;
  auto out = OutputAt(ctrl, y, HoverReference<double>());
  // THEN the horizontal velocity set-point has the norm limit, along the error direction
  EXPECT_TRUE(out.status & kPidVelocityLimited);
  EXPECT_TRUE(CompareNear(std::hypot(out.channel[1].alpha, out.channel[2].alpha), g.vel_max_xy_m_s,
                          Tolerance<double>::Rel(4), 0.0));
  EXPECT_TRUE(CompareNear(out.channel[1].alpha, out.channel[2].alpha, Tolerance<double>::Rel(2), 0.0));
  // AND the acceleration (Kv 5 = 9 m/s^2) is limited in norm, which tilts the vehicle to
  // within the attitude limit
  EXPECT_TRUE(out.status & kPidAccelLimited);
  EXPECT_TRUE(CompareNear(std::hypot(out.channel[1].v, out.channel[2].v), g.accel_max_xy_m_s2,
                          Tolerance<double>::Rel(4), 0.0));
  EXPECT_LE(std::abs(out.attitude_cmd[0]), 0.4 * (1 + Tolerance<double>::Rel(2)));
  EXPECT_LE(std::abs(out.attitude_cmd[1]), 0.4 * (1 + Tolerance<double>::Rel(2)));
  // GIVEN 5 m below the altitude reference THEN the climb rate is limited to vel_max_up
  y = HoverMeasurement<double>();
  y[0] = 5.0;
  out = OutputAt(ctrl, y, HoverReference<double>());
  EXPECT_TRUE(out.status & kPidVelocityLimited);
  EXPECT_EQ(out.channel[0].alpha, g.vel_max_up_m_s);
  EXPECT_EQ(out.channel[0].v, g.accel_max_up_m_s2);
  // AND 5 m above: the sink rate, and the downward acceleration limit
  y[0] = 15.0;
  out = OutputAt(ctrl, y, HoverReference<double>());
  EXPECT_EQ(out.channel[0].alpha, -g.vel_max_down_m_s);
  EXPECT_EQ(out.channel[0].v, -g.accel_max_down_m_s2);
  EXPECT_TRUE(CompareNear(out.u1_N, kMass * (kG - g.accel_max_down_m_s2), Tolerance<double>::Rel(4), 0.0));
  // AND a small error sets none of them
  y = HoverMeasurement<double>();
  y[2] = -0.1;
  EXPECT_EQ(OutputAt(ctrl, y, HoverReference<double>()).status, kStatusOk);
}

TEST(PidControllerTest, VelocityIntegratorIsHeldWhileTheOutputSaturates) {
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  // GIVEN 5 m below the altitude reference (acceleration at its upward limit)
  auto y = HoverMeasurement<double>();
  y[0] = 5.0;
  const auto ref = HoverReference<double>();
  auto s = ctrl.InitialState(y, ref);
  auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the altitude integrator is held (its error would push it further up)
  ASSERT_TRUE(out.status & kPidAccelLimited);
  EXPECT_TRUE(out.channel[0].status & kPidIntegratorHeld);
  EXPECT_EQ(ctrl.CalcStateDerivative(out, s).vel_integral[0], 0.0);
  // GIVEN the altitude at its reference, climbing at 0.5 m/s, but a feed-forward of
  // 10 m/s^2 (its filter 1 m/s behind the reference velocity) saturating the output upward:
  // the error (v_sp - v = -0.5) points back out of saturation, so the integrator runs
  y = HoverMeasurement<double>();
  y[1] = 0.5;
  s = ctrl.InitialState(y, ref);
  s.ref_vel_filter[0] = -1.0;
  out = ctrl.CalcOutput(y, ref, s);
  ASSERT_TRUE(out.status & kPidAccelLimited);
  EXPECT_FALSE(out.channel[0].status & kPidIntegratorHeld);
  EXPECT_LT(ctrl.CalcStateDerivative(out, s).vel_integral[0], 0.0);
  // GIVEN a small error but the integrator at its limit THEN held only outward
  const PidGains g;
  y = HoverMeasurement<double>();
  y[2] = -0.1;  // error pushes I_x upward
  s = ctrl.InitialState(y, ref);
  s.vel_integral[1] = g.vel_integrator_limit_m_s2 + 1.0;  // beyond: the output uses the limit
  out = ctrl.CalcOutput(y, ref, s);
  EXPECT_TRUE(out.channel[1].status & kPidIntegratorHeld);
  EXPECT_EQ(ctrl.CalcStateDerivative(out, s).vel_integral[1], 0.0);
  auto s_lim = s;
  s_lim.vel_integral[1] = g.vel_integrator_limit_m_s2;
  EXPECT_EQ(ctrl.CalcOutput(y, ref, s_lim).channel[1].v, out.channel[1].v);
  y[2] = 0.1;  // error pulls it back in
  out = ctrl.CalcOutput(y, ref, s);
  EXPECT_FALSE(out.channel[1].status & kPidIntegratorHeld);
  EXPECT_LT(ctrl.CalcStateDerivative(out, s).vel_integral[1], 0.0);
}

TEST(PidControllerTest, RateIntegratorIsHeldWhileTheMomentSaturates) {
  // GIVEN a moment limit of 1 N m and a roll 0.15 rad right of its reference
  ControllerConfig v = MakeVehicle();
  v.moment_limit_Nm = {1.0, 1.0, 1.0};
  const PidController<double> ctrl(PidGains{}, v);
  auto y = HoverMeasurement<double>();
  y[6] = 0.15;
  const auto ref = HoverReference<double>();
  const auto s = ctrl.InitialState(y, ref);
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN Mx = -1 N m, the bit is set, the roll rate integrator is held and the observer's
  // input as applied is the clamped moment
  ASSERT_LT(kJ[0] * out.channel[3].v, -1.0);
  EXPECT_EQ(out.moment_Nm[0], -1.0);
  EXPECT_TRUE(out.status & kMomentSaturated);
  EXPECT_TRUE(out.channel[3].status & kPidIntegratorHeld);
  EXPECT_TRUE(CompareNear(out.v_applied[3], -1.0 / kJ[0], Tolerance<double>::Rel(1), 0.0));
  const auto d = ctrl.CalcStateDerivative(out, s);
  EXPECT_EQ(d.rate_integral[0], 0.0);
  // AND the rate set-point is not at its limit (5 * 0.15 = 0.75 rad/s < 1), and the pitch
  // axis (at its reference) is not held
  EXPECT_FALSE(out.status & kPidRateLimited);
  EXPECT_FALSE(out.channel[4].status & kPidIntegratorHeld);
}

TEST(PidControllerTest, RateSetPointIsLimited) {
  // GIVEN a yaw 1 rad off (2.5 rad/s wanted, limit 0.8) THEN the set-point is -0.8 and the bit
  const PidGains g;
  const PidController<double> ctrl(g, MakeVehicle());
  auto y = HoverMeasurement<double>(1.0);
  const auto out = OutputAt(ctrl, y, HoverReference<double>());
  EXPECT_TRUE(out.status & kPidRateLimited);
  EXPECT_EQ(out.channel[5].alpha, -g.rate_max_rad_s[2]);
}

TEST(PidControllerTest, YawErrorTakesTheShortWayRound) {
  // GIVEN heading 3.1 rad and reference -3.1 rad (0.083 rad apart across +-pi)
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  const auto out = OutputAt(ctrl, HoverMeasurement<double>(3.1), HoverReference<double>(-3.1));
  // THEN the error is 3.1 - (-3.1) - 2 pi ~ -0.083 (to the left), and the moment positive
  const double e = 6.2 - 2 * std::numbers::pi;
  EXPECT_TRUE(CompareNear(out.channel[5].e1, e, 0.0, Tolerance<double>::Rel(16)));
  EXPECT_GT(out.moment_Nm[2], 0.0);
  EXPECT_LT(std::abs(out.moment_Nm[2]), 5.0);
}

TEST(PidControllerTest, DerivativeIsOnTheMeasurementNotTheReference) {
  PidGains g;
  g.rate_d = {0.05, 0.05, 0.05};
  const PidController<double> ctrl(g, MakeVehicle());
  // GIVEN a controller initialised at hover, then the reference jumps by 0.3 m in x
  auto y = HoverMeasurement<double>();
  auto ref = HoverReference<double>();
  const auto s = ctrl.InitialState(y, ref);
  ref.pos[1] = 0.3;
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the acceleration is the P term alone (no derivative kick): Kv Kp 0.3
  EXPECT_TRUE(CompareNear(out.channel[1].v, g.vel_p_xy * g.pos_p_xy * 0.3, Tolerance<double>::Rel(4), 0.0));
  // GIVEN a roll rate step of 0.1 rad/s at the reference attitude (filter state still at 0)
  y = HoverMeasurement<double>();
  ref = HoverReference<double>();
  auto s2 = ctrl.InitialState(y, ref);
  y[7] = 0.1;
  const auto out2 = ctrl.CalcOutput(y, ref, s2);
  // THEN the D term acts on the filtered derivative of the measured rate: -Kd 0.1 / tau
  const double expected = -g.rate_p[0] * 0.1 - g.rate_d[0] * 0.1 / g.rate_d_filter_tau_s;
  EXPECT_TRUE(CompareNear(out2.channel[3].v, expected, Tolerance<double>::Rel(8), 0.0));
}

TEST(PidControllerTest, SampledFilterWithTauEqualToDtIsTheBackwardDifference) {
  // GIVEN tau_rate = dt = 0.01 s and a roll rate ramp of 0.5 rad/s per sample
  PidGains g;
  g.rate_d = {0.1, 0.0, 0.0};
  g.rate_i = {0.0, 0.0, 0.0};
  g.rate_d_filter_tau_s = 0.01;
  const PidController<double> ctrl(g, MakeVehicle());
  auto y = HoverMeasurement<double>();
  const auto ref = HoverReference<double>();
  auto s = ctrl.InitialState(y, ref);
  for (int k = 1; k <= 3; ++k) {
    const double prev = y[7];
    y[7] = 0.5 * k;
    const auto out = ctrl.Step(0.01, y, ref, &s);
    // THEN the D term is -Kd (w_k - w_(k-1))/dt exactly (up to the rounding of 1/dt)
    const double p_term = g.rate_p[0] * (0.0 - y[7]);
    EXPECT_TRUE(CompareNear(out.channel[3].v - p_term, -0.1 * (y[7] - prev) / 0.01,
                            Tolerance<double>::Rel(64), 0.0))
        << k;
  }
}

TEST(PidControllerTest, IdealAttitudeInvertsTheThrustVectorAndRunsNoAttitudeLoop) {
  // GIVEN the position-only plant flag and a position error in h, x and y
  ControllerConfig v = MakeVehicle();
  v.ideal_attitude = true;
  const PidController<double> ctrl(PidGains{}, v);
  EXPECT_EQ(ctrl.num_active_channels(), 3);
  auto y = HoverMeasurement<double>();
  y[0] = 9.8;
  y[2] = 0.3;
  y[4] = -0.2;
  const auto ref = HoverReference<double>(0.4);
  const auto s = ctrl.InitialState(y, ref);
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the thrust vector u1 (ux, uy, sqrt(1 - ux^2 - uy^2)) / m equals the commanded
  // acceleration (a_x, a_y, a_h + g): the attitude is not saturated here
  ASSERT_FALSE(out.status & kAttitudeRefSaturated);
  const double c = std::sqrt(1 - out.ux * out.ux - out.uy * out.uy);
  EXPECT_TRUE(CompareNear(out.u1_N * out.ux / kMass, out.channel[1].v, 0.0, Tolerance<double>::Rel(32) * kG));
  EXPECT_TRUE(CompareNear(out.u1_N * out.uy / kMass, out.channel[2].v, 0.0, Tolerance<double>::Rel(32) * kG));
  EXPECT_TRUE(CompareNear(out.u1_N * c / kMass, out.channel[0].v + kG, Tolerance<double>::Rel(32), 0.0));
  // AND no moment, and the attitude states do not move
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out.moment_Nm[i], 0.0);
  const auto d = ctrl.CalcStateDerivative(out, s);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(d.rate_integral[i], 0.0);
    EXPECT_EQ(d.rate_filter[i], 0.0);
  }
}

TEST(PidControllerTest, ReferenceAccelerationFeedForward) {
  // GIVEN the feed-forward filter state 0.1 m/s behind the reference velocity in y
  const PidGains g;
  const PidController<double> ctrl(g, MakeVehicle());
  auto y = HoverMeasurement<double>();
  auto ref = HoverReference<double>();
  ref.pos_dot[2] = 1.0;
  y[5] = 1.0;  // flying with the reference: no velocity error
  auto s = ctrl.InitialState(y, ref);
  s.ref_vel_filter[2] = 0.9;
  const auto out = ctrl.CalcOutput(y, ref, s);
  // THEN the acceleration is the feed-forward (1.0 - 0.9)/tau_ff alone
  EXPECT_TRUE(CompareNear(out.channel[2].xc_dot, 0.1 / g.accel_ff_tau_s, Tolerance<double>::Rel(8), 0.0));
  EXPECT_TRUE(CompareNear(out.channel[2].v, 0.1 / g.accel_ff_tau_s, Tolerance<double>::Rel(8), 0.0));
  // AND with the gain at 0 there is none
  PidGains off = g;
  off.accel_ff_gain = 0.0;
  EXPECT_EQ(PidController<double>(off, MakeVehicle()).CalcOutput(y, ref, s).channel[2].v, 0.0);
}

// ---- Closed loop on the control-oriented plant ----

struct Flight {
  std::vector<double> t;
  std::vector<std::array<double, 6>> e;  ///< x1 - r per channel
  std::vector<std::uint32_t> status;
  std::uint32_t status_or{0};
  bool finite{true};
  double peak_moment_Nm{0};
  double peak_thrust_N{0};
};

using RefFn = Reference<double> (*)(double);

Reference<double> HoverRef(double) { return HoverReference<double>(); }
/// Case 1's circle (doc 01 s7): x_d = 5 sin(w t), y_d = 5 (1 - cos(w t)), h_d = 10 m.
Reference<double> CircleRef(double t) {
  const double w = 2 * std::numbers::pi / 12.0;
  Reference<double> r;
  r.pos = {10.0, 5 * std::sin(w * t), 5 * (1 - std::cos(w * t))};
  r.pos_dot = {0.0, 5 * w * std::cos(w * t), 5 * w * std::sin(w * t)};
  return r;
}

/// Flies the plant with fixed-step RK4 at 1 ms and the PID sampled at 100 Hz (Step at each
/// sample, output held), recording each sample.
Flight Fly(const PidController<double>& ctrl, const model::ControlPlant& plant,
           model::PlantState x, RefFn ref_at, double t_end) {
  constexpr double kDtPlant = 0.001;
  constexpr int kSub = 10;  // 100 Hz controller
  const std::array<double, 6> d{};
  Flight f;
  auto state = ctrl.InitialState(x, ref_at(0.0));
  const int n = static_cast<int>(std::lround(t_end / (kDtPlant * kSub)));
  for (int k = 0; k <= n; ++k) {
    const double tk = k * kDtPlant * kSub;
    const auto ref = ref_at(tk);
    const auto out = ctrl.Step(kDtPlant * kSub, x, ref, &state);
    std::array<double, 6> e{};
    for (int i = 0; i < 6; ++i) {
      e[i] = out.channel[i].e1;
      if (!std::isfinite(e[i])) f.finite = false;
    }
    if (plant.kind() == model::PlantKind::kPositionOnly) {
      for (int i = 3; i < 6; ++i) e[i] = 0.0;
    }
    f.t.push_back(tk);
    f.e.push_back(e);
    f.status.push_back(out.status);
    f.status_or |= out.status;
    f.peak_thrust_N = std::max(f.peak_thrust_N, out.u1_N);
    for (double m : out.moment_Nm) f.peak_moment_Nm = std::max(f.peak_moment_Nm, std::abs(m));
    if (!std::isfinite(out.u1_N)) f.finite = false;
    if (k == n) break;
    model::PlantInput u{out.u1_N, out.ux, out.uy, out.moment_Nm};
    for (int j = 0; j < kSub; ++j) {
      const double t = tk + j * kDtPlant;
      model::PlantState k1, k2, k3, k4, tmp;
      auto rhs = [&](double tt, const model::PlantState& xx, model::PlantState* dx) {
        plant.CalcDerivative(tt, xx, u, d, dx, tk + 0.5 * kDtPlant * kSub);
      };
      rhs(t, x, &k1);
      for (int i = 0; i < 12; ++i) tmp[i] = x[i] + 0.5 * kDtPlant * k1[i];
      rhs(t + 0.5 * kDtPlant, tmp, &k2);
      for (int i = 0; i < 12; ++i) tmp[i] = x[i] + 0.5 * kDtPlant * k2[i];
      rhs(t + 0.5 * kDtPlant, tmp, &k3);
      for (int i = 0; i < 12; ++i) tmp[i] = x[i] + kDtPlant * k3[i];
      rhs(t + kDtPlant, tmp, &k4);
      for (int i = 0; i < 12; ++i) x[i] += kDtPlant / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (double xi : x) {
      if (!std::isfinite(xi)) f.finite = false;
    }
    if (!f.finite) break;
  }
  return f;
}

/// Overshoot of channel i: the largest excursion past zero opposite to e(0), over |e(0)|.
double Overshoot(const Flight& f, int i) {
  const double e0 = f.e.front()[i];
  double os = 0.0;
  for (const auto& e : f.e) os = std::max(os, -e[i] * (e0 > 0 ? 1.0 : -1.0));
  return os / std::abs(e0);
}
/// First time after which |e_i| stays within `band`.
double SettlingTime(const Flight& f, int i, double band) {
  double ts = 0.0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    if (std::abs(f.e[k][i]) > band) ts = k + 1 < f.t.size() ? f.t[k + 1] : f.t[k];
  }
  return ts;
}
double SteadyRms(const Flight& f, int i, double after_s) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    if (f.t[k] < after_s) continue;
    sum += f.e[k][i] * f.e[k][i];
    ++n;
  }
  return std::sqrt(sum / n);
}

model::VehicleParams Vehicle() { return model::VehicleParams{}; }

TEST(PidControllerClosedLoopTest, HoverHoldFromHalfAMetreOffset) {
  // GIVEN the Case 1 vehicle 0.5 m off its hover reference in h, x and y, at rest, level
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  const model::ControlPlant plant(Vehicle(), {}, model::PlantKind::kCascade);
  model::PlantState x{};
  x[0] = 9.5;
  x[2] = 0.5;
  x[4] = -0.5;
  // WHEN flown for 12 s (RK4 1 ms, PID at 100 Hz)
  const Flight f = Fly(ctrl, plant, x, &HoverRef, 12.0);
  ASSERT_TRUE(f.finite);
  for (int i = 0; i < 3; ++i) {
    const double os = Overshoot(f, i);
    const double ts = SettlingTime(f, i, 0.02 * 0.5);
    std::cout << "[ measured ] hover " << model::ChannelName(i) << ": overshoot " << 100 * os
              << " %, 2% settling " << ts << " s, 5% settling " << SettlingTime(f, i, 0.05 * 0.5)
              << " s\n";
    // THEN each position channel converges with overshoot below 20 % and settles (2 % of
    // the offset, 1 cm) within 6 s, and ends within 1 mm
    EXPECT_LT(os, 0.20) << model::ChannelName(i);
    EXPECT_LT(ts, 6.0) << model::ChannelName(i);
    EXPECT_LT(std::abs(f.e.back()[i]), 1e-3) << model::ChannelName(i);
  }
  std::cout << "[ measured ] hover peak |M| " << f.peak_moment_Nm << " N m, peak u1 "
            << f.peak_thrust_N << " N\n";
  // AND the attitude stays inside its limit plus the loop's small lag
  for (const auto& e : f.e) {
    for (int i = 3; i < 5; ++i) EXPECT_LT(std::abs(e[i]), 0.4);
  }
}

TEST(PidControllerClosedLoopTest, TracksCaseOneCircle) {
  // GIVEN Case 1 (doc 01 s7): the 5 m circle of period 12 s from the off-reference start,
  // the plant's inertia moving to the fixed-wing values between 2 s and 10 s
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  const model::TiltSchedule tilt{0.0, std::numbers::pi / 2, 2.0, 10.0};
  const model::ControlPlant plant(Vehicle(), tilt, model::PlantKind::kCascade);
  model::PlantState x{};
  x[0] = 9.7;
  x[2] = 0.5;
  x[4] = -0.3;
  x[6] = 0.1;
  x[8] = -0.1;
  x[10] = 0.2;
  // WHEN flown for 24 s (two laps)
  const Flight f = Fly(ctrl, plant, x, &CircleRef, 24.0);
  ASSERT_TRUE(f.finite);
  // THEN after t = 4 s (scenario.steady_state_after_s) every position channel's RMS error is
  // below 0.3 m
  for (int i = 0; i < 3; ++i) {
    const double rms = SteadyRms(f, i, 4.0);
    std::cout << "[ measured ] circle " << model::ChannelName(i) << ": steady RMS " << rms << " m\n";
    EXPECT_LT(rms, 0.3) << model::ChannelName(i);
  }
  std::cout << "[ measured ] circle peak |M| " << f.peak_moment_Nm << " N m, peak u1 "
            << f.peak_thrust_N << " N\n";
}

TEST(PidControllerClosedLoopTest, SaturatedMomentsStayBoundedAndAreReported) {
  // GIVEN moments limited to 5 N m (a sixth of the rotors' ~30 N m, doc 01 s8), 2 m off in
  // x and y, 0.5 m below, yaw 0.5 rad off
  ControllerConfig v = MakeVehicle();
  v.moment_limit_Nm = {5.0, 5.0, 5.0};
  const PidController<double> ctrl(PidGains{}, v);
  const model::ControlPlant plant(Vehicle(), {}, model::PlantKind::kCascade);
  model::PlantState x{};
  x[0] = 9.5;
  x[2] = 2.0;
  x[4] = -2.0;
  x[10] = 0.5;
  // WHEN flown for 20 s
  const Flight f = Fly(ctrl, plant, x, &HoverRef, 20.0);
  // THEN the saturation is reported, nothing is NaN, and the loop still converges
  ASSERT_TRUE(f.finite);
  EXPECT_TRUE(f.status_or & kMomentSaturated);
  EXPECT_TRUE(f.status_or & kPidIntegratorHeld);
  EXPECT_LE(f.peak_moment_Nm, 5.0);
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(f.e.back()[i]), 0.01) << model::ChannelName(i);
  // AND at the end nothing saturates any more
  EXPECT_EQ(f.status.back() & kSwitches, 0u);
  EXPECT_EQ(f.status.back() & std::uint32_t{kMomentSaturated}, 0u);
}

/// The continuous form: plant and controller states integrated together by RK4 at 1 ms.
Flight FlyContinuous(const PidController<double>& ctrl, const model::ControlPlant& plant,
                     model::PlantState x, RefFn ref_at, double t_end) {
  constexpr double kDt = 0.001;
  const std::array<double, 6> d{};
  struct Z {
    model::PlantState x;
    PidState<double> c;
  };
  auto rhs = [&](double t, const Z& z, Z* dz) {
    const auto out = ctrl.CalcOutput(z.x, ref_at(t), z.c);
    const model::PlantInput u{out.u1_N, out.ux, out.uy, out.moment_Nm};
    plant.CalcDerivative(t, z.x, u, d, &dz->x);
    dz->c = ctrl.CalcStateDerivative(out, z.c);
  };
  auto axpy = [](const Z& a, double h, const Z& b) {
    Z r = a;
    for (int i = 0; i < 12; ++i) r.x[i] += h * b.x[i];
    for (int i = 0; i < 3; ++i) {
      r.c.vel_integral[i] += h * b.c.vel_integral[i];
      r.c.vel_filter[i] += h * b.c.vel_filter[i];
      r.c.ref_vel_filter[i] += h * b.c.ref_vel_filter[i];
      r.c.rate_integral[i] += h * b.c.rate_integral[i];
      r.c.rate_filter[i] += h * b.c.rate_filter[i];
    }
    return r;
  };
  Z z{x, ctrl.InitialState(x, ref_at(0.0))};
  Flight f;
  const int n = static_cast<int>(std::lround(t_end / kDt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * kDt;
    if (k % 10 == 0) {
      const auto out = ctrl.CalcOutput(z.x, ref_at(t), z.c);
      std::array<double, 6> e{};
      for (int i = 0; i < 6; ++i) e[i] = out.channel[i].e1;
      f.t.push_back(t);
      f.e.push_back(e);
      f.status.push_back(out.status);
      f.status_or |= out.status;
      for (double v : e) f.finite = f.finite && std::isfinite(v);
    }
    if (k == n || !f.finite) break;
    Z k1, k2, k3, k4;
    rhs(t, z, &k1);
    rhs(t + 0.5 * kDt, axpy(z, 0.5 * kDt, k1), &k2);
    rhs(t + 0.5 * kDt, axpy(z, 0.5 * kDt, k2), &k3);
    rhs(t + kDt, axpy(z, kDt, k3), &k4);
    z = axpy(axpy(axpy(axpy(z, kDt / 6, k1), kDt / 3, k2), kDt / 3, k3), kDt / 6, k4);
  }
  return f;
}

TEST(PidControllerClosedLoopTest, ContinuousFormHoverHoldMatchesTheSampledOne) {
  // GIVEN the hover offset of HoverHoldFromHalfAMetreOffset
  const PidController<double> ctrl(PidGains{}, MakeVehicle());
  const model::ControlPlant plant(Vehicle(), {}, model::PlantKind::kCascade);
  model::PlantState x{};
  x[0] = 9.5;
  x[2] = 0.5;
  x[4] = -0.5;
  // WHEN the continuous form (integrators and filters as ODE states) is flown for 12 s
  const Flight fc = FlyContinuous(ctrl, plant, x, &HoverRef, 12.0);
  const Flight fs = Fly(ctrl, plant, x, &HoverRef, 12.0);
  ASSERT_TRUE(fc.finite);
  ASSERT_EQ(fc.t.size(), fs.t.size());
  for (int i = 0; i < 3; ++i) {
    // THEN it meets the same specification
    EXPECT_LT(Overshoot(fc, i), 0.20) << model::ChannelName(i);
    EXPECT_LT(SettlingTime(fc, i, 0.01), 6.0) << model::ChannelName(i);
    // AND the 100 Hz sampled flight stays within 5 % of the offset of it at every sample
    // (the sampling delay of 5 ms on average against a 0.5 m transient of ~3 s)
    double worst = 0.0;
    for (std::size_t k = 0; k < fc.t.size(); ++k) worst = std::max(worst, std::abs(fc.e[k][i] - fs.e[k][i]));
    std::cout << "[ measured ] continuous vs sampled " << model::ChannelName(i) << ": max |de| " << worst << " m\n";
    EXPECT_LT(worst, 0.05 * 0.5) << model::ChannelName(i);
  }
}

TEST(PidControllerClosedLoopTest, IdealAttitudePlantHoverHold) {
  // GIVEN the position-only plant (Case 2's ideal attitude) and the flag set, 0.5 m off
  ControllerConfig v = MakeVehicle();
  v.ideal_attitude = true;
  const PidController<double> ctrl(PidGains{}, v);
  const model::ControlPlant plant(Vehicle(), {}, model::PlantKind::kPositionOnly);
  model::PlantState x{};
  x[0] = 9.5;
  x[2] = 0.5;
  x[4] = -0.5;
  // WHEN flown for 12 s THEN it converges without overshoot above 20 % and settles in 6 s
  const Flight f = Fly(ctrl, plant, x, &HoverRef, 12.0);
  ASSERT_TRUE(f.finite);
  for (int i = 0; i < 3; ++i) {
    std::cout << "[ measured ] ideal-attitude hover " << model::ChannelName(i) << ": overshoot "
              << 100 * Overshoot(f, i) << " %, 2% settling " << SettlingTime(f, i, 0.01) << " s\n";
    EXPECT_LT(Overshoot(f, i), 0.20);
    EXPECT_LT(SettlingTime(f, i, 0.01), 6.0);
  }
  EXPECT_EQ(f.status_or & kMomentSaturated, 0u);
}

}  // namespace
}  // namespace tricert::controller
