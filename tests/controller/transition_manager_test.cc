// Tests of controller/transition_manager.h and controller/transition_controller.h (issue 3,
// deliverable 4): the blend factor's endpoints, the tilt schedule (monotone, rate-limited,
// P2 latched), the known lift term's sign and its agreement with the plant's aerodynamics,
// the validation messages, and a step that allocates nothing, for every controller scalar.
//
// This program replaces the global operator new to count allocations.

#include "controller/transition_manager.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "common/errors.h"
#include "common/rng.h"
#include "controller/allocation.h"
#include "controller/transition_config.h"
#include "controller/transition_controller.h"
#include "model/aerodynamics.h"
#include "model/vehicle_params.h"
#include "tests/common/allocation_counter.h"
#include "tests/common/compare.h"
#include "tests/common/scalar_types.h"

namespace tricert::controller {
namespace {

using ::tricert::testing::CompareNear;
using ::tricert::testing::Tolerance;

constexpr double kDeg = std::numbers::pi / 180.0;

TransitionConfig Shipped() { return TransitionAeroFromVehicle(model::VehicleParams{}); }

template <typename T>
class TransitionManagerTest : public ::testing::Test {};
TYPED_TEST_SUITE(TransitionManagerTest, ::tricert::testing::FlightScalars);

TYPED_TEST(TransitionManagerTest, BlendFactorEndpoints) {
  using T = TypeParam;
  // GIVEN the shipped blend (10 m/s) and transition (16 m/s) airspeeds
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  // THEN w is 0 at and below the blend airspeed, 1 at and above the transition airspeed,
  // linear in between, and monotone
  EXPECT_EQ(m.BlendFactor(T(0)), T(0));
  EXPECT_EQ(m.BlendFactor(T(c.blend_airspeed_m_s)), T(0));
  EXPECT_EQ(m.BlendFactor(T(c.transition_airspeed_m_s)), T(1));
  EXPECT_EQ(m.BlendFactor(T(40)), T(1));
  const double mid = 0.5 * (c.blend_airspeed_m_s + c.transition_airspeed_m_s);
  EXPECT_TRUE(CompareNear(static_cast<double>(m.BlendFactor(static_cast<T>(mid))), 0.5, 0, Tolerance<T>::Rel(8)));
  T last(-1);
  for (int k = 0; k <= 300; ++k) {
    const T w = m.BlendFactor(static_cast<T>(0.1 * k));
    EXPECT_LE(last, w) << 0.1 * k;
    last = w;
  }
}

TYPED_TEST(TransitionManagerTest, TiltScheduleIsMonotoneRateLimitedAndLatched) {
  using T = TypeParam;
  // GIVEN the shipped schedule, a transition requested and an airspeed that rises from 0 to
  // 20 m/s over 10 s, then DROPS back below the transition airspeed
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  TransitionState<T> s;
  const T dt(0.01);
  double p2_started_at = -1, fw_at = -1;
  T last = s.tilt_rad;
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.01 * k;
    const double va = t < 10 ? 2.0 * t : 14.0;  // 14 < 16 m/s after t = 10 s
    m.Advance(dt, true, static_cast<T>(va), &s);
    // THEN the command never decreases and never moves faster than tilt_rate_rad_s
    EXPECT_LE(static_cast<double>(last), static_cast<double>(s.tilt_rad) + 1e-12) << t;
    EXPECT_LE(static_cast<double>(s.tilt_rad - last), c.tilt_rate_rad_s * 0.01 * (1 + 1e-5)) << t;
    last = s.tilt_rad;
    if (p2_started_at < 0 && s.p2 > T(0)) p2_started_at = t;
    if (fw_at < 0 && (m.PhaseBits(true, s) & kFixedWing)) fw_at = t;
    // AND below the transition airspeed (before P2) it holds at most the transition tilt
    if (p2_started_at < 0) {
      EXPECT_LE(static_cast<double>(s.tilt_rad), c.transition_tilt_rad * (1 + 1e-6)) << t;
    }
  }
  // AND P2 starts when the airspeed reaches 16 m/s (t = 8 s) and, latched, completes at
  // exactly the fixed-wing tilt although the airspeed fell back to 14 m/s
  EXPECT_NEAR(p2_started_at, 8.0, 0.011);
  EXPECT_GT(fw_at, p2_started_at);
  EXPECT_EQ(s.p2, T(1));
  EXPECT_EQ(s.tilt_rad, T(c.fixed_wing_tilt_rad));
  // AND without a request the target is 0 and the command returns to it at the
  // back-transition's rate (PX4 VT_BT_TILT_DUR: fixed-wing tilt / back_tilt_duration_s)
  EXPECT_EQ(m.TiltTarget(false, T(1)), T(0));
  m.Advance(dt, false, T(20), &s);
  EXPECT_TRUE(CompareNear(static_cast<double>(s.tilt_rad),
                          c.fixed_wing_tilt_rad * (1 - 0.01 / c.back_tilt_duration_s), 0, Tolerance<T>::Rel(16)));
}

/// The manager after a front transition: fixed-wing tilt, P2 done, the x hold at x.
template <typename T>
TransitionState<T> InFixedWing(const TransitionConfig& c, double x_m, double x_dot_m_s) {
  TransitionState<T> s;
  s.tilt_rad = static_cast<T>(c.fixed_wing_tilt_rad);
  s.p2 = T(1);
  s.x_hold_m = static_cast<T>(x_m);
  s.x_hold_dot_m_s = static_cast<T>(x_dot_m_s);
  return s;
}

TYPED_TEST(TransitionManagerTest, BackTransitionTiltsBackAtItsRateAndHandsBackOnItsConditions) {
  using T = TypeParam;
  // GIVEN the shipped back-transition (tilt back in 1 s, ramp 3 s, hand-back below 5 m/s)
  // and a vehicle in fixed-wing flight that, once the airspeed command is 0, slows from
  // 18 m/s at 2 m/s^2 (so Va < 5 m/s from t = 6.5 s)
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  TransitionState<T> s = InFixedWing<T>(c, 0, 18);
  const double dt = 0.01, back_rate = c.fixed_wing_tilt_rad / c.back_tilt_duration_s;
  double tilt_back_at = -1, handed_at = -1, x = 0;
  T last = s.tilt_rad;
  for (int k = 0; k < 800; ++k) {
    const double t = dt * k, va = std::max(18.0 - 2.0 * t, 0.0);
    // THEN it is the back-transition, x released, until the hand-back, then hover
    const TransitionPhase phase = m.PhaseOf(false, s);
    if (handed_at < 0) {
      ASSERT_EQ(phase, TransitionPhase::kBack) << t;
      EXPECT_EQ(m.PhaseBits(false, s), kBackTransition) << t;
      EXPECT_TRUE(m.XReleased(false, s)) << t;
    } else {
      ASSERT_EQ(phase, TransitionPhase::kHoverAfterBack) << t;
      EXPECT_EQ(m.PhaseBits(false, s), 0u) << t;
      EXPECT_FALSE(m.XReleased(false, s)) << t;
    }
    m.Advance(static_cast<T>(dt), false, static_cast<T>(va), &s, static_cast<T>(x), static_cast<T>(va));
    x += dt * va;
    // AND the tilt command never rises and moves at most back_rate dt per step
    EXPECT_LE(static_cast<double>(s.tilt_rad), static_cast<double>(last) + 1e-12) << t;
    EXPECT_LE(static_cast<double>(last - s.tilt_rad), back_rate * dt * (1 + 1e-5)) << t;
    last = s.tilt_rad;
    if (tilt_back_at < 0 && s.tilt_rad == T(0)) tilt_back_at = t + dt;
    if (handed_at < 0 && m.PhaseOf(false, s) == TransitionPhase::kHoverAfterBack) handed_at = t + dt;
  }
  // AND the tilt is back after about back_tilt_duration_s (its last 1/k_a s exponential,
  // closed at 1 mrad), exactly 0
  EXPECT_GT(tilt_back_at, c.back_tilt_duration_s);
  EXPECT_LT(tilt_back_at, c.back_tilt_duration_s + 0.5);
  EXPECT_EQ(s.tilt_rad, T(0));
  // AND the hand-back waits for b = 1 (t = 3 s) and Va below the hand-back airspeed 5 m/s
  // (t = 6.5 s, ramped over 0.5 m/s: 0.25 s), then takes 0.5 s
  EXPECT_GT(handed_at, 6.5 + 0.5);
  EXPECT_LT(handed_at, 6.5 + 0.5 + 0.25 + 0.05);
  EXPECT_TRUE(CompareNear(static_cast<double>(s.back_s), handed_at, 0, 0.011));
}

TYPED_TEST(TransitionManagerTest, BackTransitionTimesOutWithoutTheBlendAirspeed) {
  using T = TypeParam;
  // GIVEN a vehicle that does not slow below the hand-back airspeed (12 m/s throughout)
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  TransitionState<T> s = InFixedWing<T>(c, 0, 12);
  double handed_at = -1;
  for (int k = 0; k < 1200 && handed_at < 0; ++k) {
    m.Advance(T(0.01), false, T(12), &s, T(0), T(12));
    if (m.PhaseOf(false, s) == TransitionPhase::kHoverAfterBack) handed_at = 0.01 * (k + 1);
  }
  // THEN x is handed back once back_duration_s (PX4 VT_B_TRANS_DUR) passed, not before
  EXPECT_GT(handed_at, c.back_duration_s);
  EXPECT_LT(handed_at, c.back_duration_s + 0.5 + 0.5 + 0.05);
}

TYPED_TEST(TransitionManagerTest, XHoldIsCapturedBumplessAndBrakesAtTheStatedDeceleration) {
  using T = TypeParam;
  // GIVEN the hold tracking, from a 8 m/s velocity error, a vehicle at 8 m/s in a
  // back-transition whose tilt is back and ramp done, with the airspeed above the hand-back
  // airspeed for 1 s and below it from then on
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  TransitionState<T> s = InFixedWing<T>(c, 40, 0);
  s.tilt_rad = T(0);
  s.back_s = static_cast<T>(c.back_ramp_s + 1);
  const double dt = 0.01, v0 = 8;
  double x = 40;
  int k = 0;
  for (; m.PhaseOf(false, s) == TransitionPhase::kBack && k < 1000; ++k) {
    const double va = k < 100 ? 12 : 4;
    m.Advance(static_cast<T>(dt), false, static_cast<T>(va), &s, static_cast<T>(x), static_cast<T>(v0));
    x += dt * v0;
  }
  // THEN at the hand-back (after 1 s of tracking at k_h = 20 1/s) the hold is the
  // vehicle's position and velocity: the x channel starts with e1 ~ 0 and e1' ~ 0
  ASSERT_EQ(m.PhaseOf(false, s), TransitionPhase::kHoverAfterBack);
  EXPECT_TRUE(CompareNear(static_cast<double>(s.x_hold_dot_m_s), v0, 0, 0.05));
  EXPECT_TRUE(CompareNear(static_cast<double>(s.x_hold_m), x, 0, 0.05 + 1e-3 * x));
  // AND from then on it brakes at back_deceleration_m_s2 (VT_B_DEC_MSS) above
  // back_deceleration / k_v, exponentially below, and comes to rest where that law stops
  // (the forward-Euler sum overshoots the integral by dt (v_h - v1) / 2 ~ 0.03 m)
  const double dec = c.back_deceleration_m_s2, k_v = c.airspeed_gain_1_s, v1 = dec / k_v;
  const double x_h = static_cast<double>(s.x_hold_m), v_h = static_cast<double>(s.x_hold_dot_m_s);
  for (int j = 0; j < 3000; ++j) {
    const double v = static_cast<double>(s.x_hold_dot_m_s);
    m.Advance(static_cast<T>(dt), false, T(0), &s, static_cast<T>(x), T(0));
    const double a = (static_cast<double>(s.x_hold_dot_m_s) - v) / dt;
    if (v > v1 + 0.1) EXPECT_TRUE(CompareNear(a, -dec, 0, Tolerance<T>::Rel(64) * 8 / dt)) << j;
    EXPECT_GE(static_cast<double>(s.x_hold_dot_m_s), 0.0) << j;
  }
  const double stop = x_h + (v_h * v_h - v1 * v1) / (2 * dec) + v1 / k_v;
  EXPECT_TRUE(CompareNear(static_cast<double>(s.x_hold_m), stop, 0, 0.08)) << "x_h " << x_h;
  EXPECT_LT(static_cast<double>(s.x_hold_dot_m_s), 1e-6);
}

TYPED_TEST(TransitionManagerTest, BrakingLawAndMulticopterWeight) {
  using T = TypeParam;
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  // GIVEN the braking law -sign(v) min(2 m/s^2, 0.8 v) THEN
  EXPECT_EQ(m.BrakingAcceleration(T(18)), T(-2));
  EXPECT_EQ(m.BrakingAcceleration(T(-18)), T(2));
  EXPECT_EQ(m.BrakingAcceleration(T(0)), T(0));
  EXPECT_TRUE(CompareNear(static_cast<double>(m.BrakingAcceleration(T(1))), -0.8, 0, Tolerance<T>::Rel(8)));
  // AND the multicopter weight is min(c / back_ramp_s, 1 - w), clamped to [0, 1]: the
  // ramp (VT_B_TRANS_RAMP) and the wing slowed below the blend both needed
  TransitionState<T> s;
  EXPECT_EQ(m.BackMulticopterWeight(s, T(0)), T(0));
  s.back_s = static_cast<T>(0.5 * c.back_ramp_s);
  EXPECT_EQ(m.BackMulticopterWeight(s, T(1)), T(0));
  EXPECT_TRUE(CompareNear(static_cast<double>(m.BackMulticopterWeight(s, T(0))), 0.5, 0, Tolerance<T>::Rel(8)));
  EXPECT_TRUE(CompareNear(static_cast<double>(m.BackMulticopterWeight(s, T(0.75))), 0.25, 0, Tolerance<T>::Rel(8)));
  s.back_s = static_cast<T>(2 * c.back_ramp_s);
  EXPECT_EQ(m.BackMulticopterWeight(s, T(0)), T(1));
}

TYPED_TEST(TransitionManagerTest, TiltTargetIsMonotoneInThePhase) {
  using T = TypeParam;
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m(c);
  T last(-1);
  for (int k = 0; k <= 100; ++k) {
    const T a = m.TiltTarget(true, static_cast<T>(0.01 * k));
    EXPECT_LE(last, a);
    last = a;
  }
  EXPECT_EQ(m.TiltTarget(true, T(0)), T(c.transition_tilt_rad));
  EXPECT_EQ(m.TiltTarget(true, T(1)), T(c.fixed_wing_tilt_rad));
}

TYPED_TEST(TransitionManagerTest, PositiveLiftReducesTheThrustDemand) {
  using T = TypeParam;
  // GIVEN level attitude, rotors vertical and the vehicle's weight to carry
  const TransitionManager<T> m(Shipped());
  const T weight(88.2);
  const T without = m.ThrustWithKnownLift(weight, T(0), T(0), T(0), T(0), T(0.5), T(0), T(225));
  // WHEN the wing lifts 30 N up
  const T with = m.ThrustWithKnownLift(weight, T(30), T(0), T(0), T(0), T(0.5), T(0), T(225));
  // THEN the rotors are asked for exactly 30 N less; a wing lifting more than the weight
  // asks for none (not a negative thrust); negative lift asks for more
  EXPECT_TRUE(CompareNear(static_cast<double>(without - with), 30.0, 0, 1e-4));
  EXPECT_EQ(m.ThrustWithKnownLift(weight, T(100), T(0), T(0), T(0), T(0.5), T(0), T(225)), T(0));
  EXPECT_GT(m.ThrustWithKnownLift(weight, T(-10), T(0), T(0), T(0), T(0.5), T(0), T(225)), without);
}

TYPED_TEST(TransitionManagerTest, KnownLiftPointsUpInForwardFlight) {
  using T = TypeParam;
  // GIVEN 18 m/s level flight north at the trim pitch (alpha = theta = 8.25 deg)
  const TransitionManager<T> m(Shipped());
  const T theta = static_cast<T>(8.25 * kDeg);
  const AirData<T> air = m.CalcAirData(T(0), theta, T(0), T(0), T(18), T(0));
  // THEN alpha equals the pitch, the flight path is level, and the lift is up (about the
  // weight: the 18 m/s trim carries 88 N with the elevator's lift and the rotor's share)
  EXPECT_TRUE(CompareNear(static_cast<double>(air.alpha_rad), 8.25 * kDeg, 0, 1e-5));
  EXPECT_TRUE(CompareNear(static_cast<double>(air.gamma_rad), 0.0, 0, 1e-6));
  EXPECT_TRUE(CompareNear(static_cast<double>(air.airspeed_m_s), 18.0, 0, 1e-4));
  const KnownAeroForce<T> f = m.CalcKnownAero(air, T(0), theta, T(0));
  EXPECT_GT(f.Up(), T(70));
  EXPECT_LT(f.Up(), T(100));
  EXPECT_LT(f.ned_N[0], T(0));  // drag points back
}

TEST(TransitionManagerTest, LiftAndDragAreThePlantsAerodynamics) {
  // GIVEN the shipped wing
  const model::VehicleParams p;
  const TransitionManager<double> m(Shipped());
  // THEN C_L and C_D equal model/aerodynamics.h's over attached flow, the stall and beyond,
  // to the bit: both evaluate the one polar of model/aero_polar.h
  for (double a_deg = -60; a_deg <= 90; a_deg += 2.5) {
    const double a = a_deg * kDeg;
    EXPECT_EQ(m.LiftCoefficient(a), model::LiftCoefficient(p.aero, a)) << a_deg;
    EXPECT_EQ(m.DragCoefficient(a), model::DragCoefficient(p.aero, a, p.AeroRef().AspectRatio())) << a_deg;
  }
}

TEST(TransitionManagerTest, FrontShareIsThePitchBalance) {
  // GIVEN the shipped geometry: V_f / u1 = 1 / (1 + cos(g3) L2 / (L3 cos g3 + k sin g3))
  const TransitionConfig c = Shipped();
  EXPECT_TRUE(CompareNear(c.front_thrust_share, 0.6067, 0, 5e-4));
}

TEST(TransitionManagerTest, ValidationNamesFieldValueAndRange) {
  // GIVEN the shipped configuration THEN it is valid
  EXPECT_TRUE(CheckTransitionConfig(Shipped()).ok());
  // WHEN the transition airspeed is not above the blend airspeed
  TransitionConfig c = Shipped();
  c.transition_airspeed_m_s = c.blend_airspeed_m_s;
  const TransitionConfigIssue issue = CheckTransitionConfig(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.field, "transition_airspeed_m_s");
  // THEN the host error names where, the field, the value and the expected range
  try {
    ValidateOrThrow(c, "transition");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "transition.transition_airspeed_m_s = 10 m/s: expected a value > 10 m/s (bound: blend_airspeed_m_s)");
  }
  // AND each of these is refused with its own field name
  struct Bad {
    const char* field;
    void (*set)(TransitionConfig*);
  };
  const Bad bad[] = {
      {"transition_tilt_rad", [](TransitionConfig* k) { k->transition_tilt_rad = k->fixed_wing_tilt_rad; }},
      {"tilt_rate_rad_s", [](TransitionConfig* k) { k->tilt_rate_rad_s = 0; }},
      {"alpha_max_rad", [](TransitionConfig* k) { k->alpha_max_rad = k->alpha_max_transition_rad - 0.01; }},
      {"p2_duration_s", [](TransitionConfig* k) { k->p2_duration_s = std::nan(""); }},
      {"front_thrust_share", [](TransitionConfig* k) { k->front_thrust_share = 1.5; }},
      // alpha_min is a lower clamp below the zero-alpha lift: negative (the scenario reader
      // and this check used to disagree, (-pi/2, 0) against (-pi/2, pi/2)).
      {"alpha_min_rad", [](TransitionConfig* k) { k->alpha_min_rad = 0.05; }},
      // The back-transition's (PX4's ranges: VT_BT_TILT_DUR [0.1, 10], VT_B_TRANS_DUR
      // [0.1, 20], VT_B_DEC_MSS [0.5, 10], VT_B_TRANS_RAMP within VT_B_TRANS_DUR).
      {"back_tilt_duration_s", [](TransitionConfig* k) { k->back_tilt_duration_s = 0.05; }},
      {"back_duration_s", [](TransitionConfig* k) { k->back_duration_s = 25; }},
      {"back_ramp_s", [](TransitionConfig* k) { k->back_ramp_s = k->back_duration_s + 1; }},
      {"back_ramp_s", [](TransitionConfig* k) { k->back_ramp_s = 0; }},
      {"back_deceleration_m_s2", [](TransitionConfig* k) { k->back_deceleration_m_s2 = 0.4; }},
      {"hold_gain_1_s", [](TransitionConfig* k) { k->hold_gain_1_s = 0; }},
  };
  for (const Bad& b : bad) {
    TransitionConfig k = Shipped();
    b.set(&k);
    const auto i = CheckTransitionConfig(k);
    ASSERT_FALSE(i.ok()) << b.field;
    EXPECT_STREQ(i.field, b.field);
  }
}

template <typename T>
class TransitionControllerTest : public ::testing::Test {};
TYPED_TEST_SUITE(TransitionControllerTest, ::tricert::testing::FlightScalars);

ControllerConfig ShippedController() {
  ControllerConfig c;
  for (int i = 0; i < 6; ++i) {
    c.channels[i].gains = i < 3 ? ChannelGains{1.0, 2.0, 10.0, 0.2} : ChannelGains{};
    c.channels[i].kb = i < 3 ? 1.0 : 0.35;
  }
  c.attitude_limit_rad = 23 * kDeg;
  return c;
}

TYPED_TEST(TransitionControllerTest, WingLiftLowersTheRotorThrustAndTheStepDoesNotAllocate) {
  using T = TypeParam;
  // GIVEN the controller at the 18 m/s trim attitude with the transition requested
  const TransitionController<T> ctrl(ShippedController(), Shipped());
  Measurement<T> y{};
  y[0] = T(30);
  y[8] = static_cast<T>(8.25 * kDeg);
  Reference<T> ref;
  ref.pos = {T(30), T(0), T(0)};
  ref.airspeed_m_s = T(18);
  TransitionControllerState<T> s = ctrl.InitialState(y, ref);
  const ControllerOutput<T> still = ctrl.CalcOutput(y, ref, s);
  // WHEN the vehicle moves north at 16 m/s (the wing lifts) instead of standing still
  y[3] = T(16);
  s = ctrl.InitialState(y, ref);
  const long before = ::tricert::testing::AllocationCount();
  const ControllerOutput<T> moving = ctrl.Step(T(0.01), y, ref, &s);
  EXPECT_EQ(::tricert::testing::AllocationCount(), before);
  // THEN the rotors are asked for less thrust, x is released, the phase is P1 and the
  // manager's tilt command has started toward the transition tilt
  EXPECT_LT(moving.u1_N, still.u1_N - T(30));
  EXPECT_NE(moving.released_mask & (1u << 1), 0u);
  EXPECT_NE(moving.status & kTransitionP1, 0u);
  EXPECT_TRUE(moving.transition.active);
  EXPECT_GT(s.manager.tilt_rad, T(0));
}

}  // namespace
}  // namespace tricert::controller

namespace tricert::controller {
namespace {

TEST(TransitionAllocationTest, FixedWingGuardGivesTheForwardThrustAndTheYaw) {
  // GIVEN the vehicle's allocation at 90 deg of collective tilt and 18 m/s
  const model::VehicleParams p;
  const ControlAllocator<double> alloc(FromVehicle(p));
  AllocationInput<double> in;
  in.collective_tilt_rad = std::numbers::pi / 2;
  in.airspeed_m_s = 18.0;
  in.moment_Nm = {0.5, 0.3, 1.2};
  // WHEN no forward thrust is asked for THEN the guard leaves the rotors at zero (as before)
  const auto off = alloc.Allocate(in);
  EXPECT_NE(off.status & kFixedWingGuard, 0u);
  for (double w : off.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
  // WHEN 20 N of forward thrust is asked for
  in.forward_thrust_N = 20.0;
  const auto out = alloc.Allocate(in);
  // THEN the front pair gives 20 N along x_b, the rear is off, and the moments are met
  // (yaw by the pair's differential, roll and pitch by the elevons): no shortfall
  const double kf = p.thrust_coeff_N_s2;
  const double t0 = kf * out.rotor_speed_rad_s[0] * out.rotor_speed_rad_s[0];
  const double t1 = kf * out.rotor_speed_rad_s[1] * out.rotor_speed_rad_s[1];
  EXPECT_TRUE(CompareNear(t0 + t1, 20.0, 1e-9, 1e-9));
  EXPECT_EQ(out.rotor_speed_rad_s[2], 0.0);
  EXPECT_GT(t0, t1);  // positive yaw (nose right): the left rotor pushes harder
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(CompareNear(out.shortfall[i], 0.0, 0, 1e-9)) << i;
  EXPECT_EQ(out.status & (kYawReduced | kRollPitchReduced), 0u);
}

// ---- Every scalar of the list (double, float, interval, MPFR) vs the double reference ----

template <typename T>
class TransitionManagerEveryScalarTest : public ::testing::Test {};
TYPED_TEST_SUITE(TransitionManagerEveryScalarTest, ::tricert::testing::ControllerScalars);

TYPED_TEST(TransitionManagerEveryScalarTest, AirDataAeroAndGuidanceMatchTheDoubleReference) {
  using T = TypeParam;
  using ::tricert::testing::FromDouble;
  using ::tricert::testing::ToDouble;
  // GIVEN the shipped manager and 500 seeded wing-borne states: attitude within 0.3 rad,
  // NED velocity 8..25 m/s north with +-3 m/s east and down, a wind estimate within 2 m/s
  // (so alpha and gamma come from atan2, C_L and C_D from exp, the airspeed from sqrt)
  const TransitionConfig c = Shipped();
  const TransitionManager<T> m_t(c);
  const TransitionManager<double> m_d(c);
  const CounterRng rng(31, 7);
  for (std::uint64_t k = 0; k < 500; ++k) {
    auto draw = [&](int j, double lo, double hi) {
      return FromDouble<T>(lo + (hi - lo) * rng.Uniform(4 * k + j / 4, j % 4));
    };
    const T phi = draw(0, -0.3, 0.3), theta = draw(1, -0.3, 0.3), psi = draw(2, -3, 3);
    const T vn = draw(3, 8, 25), ve = draw(4, -3, 3), h_dot = draw(5, -3, 3);
    const std::array<T, 3> wind{draw(6, -2, 2), draw(7, -2, 2), draw(8, -1, 1)};
    const T tilt = draw(9, 0, 1.5), v_cmd = draw(10, 10, 25);
    const double phid = ToDouble(phi), thetad = ToDouble(theta), psid = ToDouble(psi);
    const std::array<double, 3> windd{ToDouble(wind[0]), ToDouble(wind[1]), ToDouble(wind[2])};
    // WHEN the air data, the known aerodynamic force and the guidance laws are computed
    const AirData<T> a_t = m_t.CalcAirData(phi, theta, psi, h_dot, vn, ve, wind);
    const AirData<double> a_d =
        m_d.CalcAirData(phid, thetad, psid, ToDouble(h_dot), ToDouble(vn), ToDouble(ve), windd);
    const KnownAeroForce<T> f_t = m_t.CalcKnownAero(a_t, phi, theta, psi);
    const KnownAeroForce<double> f_d = m_d.CalcKnownAero(a_d, phid, thetad, psid);
    const T fwd_t = m_t.ForwardThrust(v_cmd, a_t, f_t, T(9), T(9.8));
    const double fwd_d = m_d.ForwardThrust(ToDouble(v_cmd), a_d, f_d, 9.0, 9.8);
    const T pitch_t = m_t.FixedWingPitch(T(88.2), fwd_t, a_t, phi, theta, tilt);
    const double pitch_d = m_d.FixedWingPitch(88.2, fwd_d, a_d, phid, thetad, ToDouble(tilt));
    // THEN they agree within epsilons of the coarser type (rotations: a few roundings of
    // terms up to 30 m/s; alpha = atan2 of them; the force ~ q S C ~ 100 N through exp and
    // the post-stall blend; the guidance clamps decide alike away from their limits)
    const double tv = Tolerance<T>::VsDouble(64) * 30;
    EXPECT_TRUE(CompareNear(a_t.airspeed_m_s, a_d.airspeed_m_s, 0.0, tv)) << k;
    EXPECT_TRUE(CompareNear(a_t.alpha_rad, a_d.alpha_rad, 0.0, Tolerance<T>::VsDouble(64) * 3)) << k;
    EXPECT_TRUE(CompareNear(a_t.gamma_rad, a_d.gamma_rad, 0.0, Tolerance<T>::VsDouble(64) * 3)) << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(f_t.ned_N[i], f_d.ned_N[i], 0.0, Tolerance<T>::VsDouble(1024) * 200)) << k;
    }
    EXPECT_TRUE(CompareNear(fwd_t, fwd_d, 0.0, Tolerance<T>::VsDouble(1024) * 200)) << k;
    EXPECT_TRUE(CompareNear(pitch_t, pitch_d, 0.0, Tolerance<T>::VsDouble(1024) * 3)) << k;
  }
}

}  // namespace
}  // namespace tricert::controller
