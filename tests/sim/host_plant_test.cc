// Tests of sim/host_plant: the control-oriented model and the full vehicle behind one
// interface (initial state, the control-oriented view and its rate, the allocation path).

#include "sim/host_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tests/common/compare.h"
#include "tests/common/files.h"
#include "sim/simulate.h"

namespace tricert::sim {
namespace {

using tricert::testing::CompareNear;
using tricert::testing::kSourceDir;
using tricert::testing::ReadText;
using tricert::testing::ScenarioText;

const std::string kFullHover = kSourceDir + "/scenarios/paper_case1_full_hover.toml";

TEST(HostPlantTest, FullVehicleStartsAtTheScenariosInitialState) {
  // GIVEN Case 1 on the full vehicle (off the reference, tilted, with an initial yaw)
  Scenario s = LoadScenario(kFullHover);
  s.initial[1] = 0.3;   // h' [m/s]
  s.initial[3] = -0.5;  // x'
  s.initial[7] = 0.2;   // phi' [rad/s]
  s.initial[11] = -0.1; // psi'
  const auto plant = MakeHostPlant(s);
  ASSERT_EQ(plant->size(), model::full_state::kSize);
  // WHEN its initial state is seen through the control-oriented view
  const auto x0 = plant->InitialState();
  const auto view = plant->ControlView(x0.data());
  // THEN it is the scenario's [initial] table: NED velocity and Euler rates round-trip
  // through the body velocity and body rates (a few roundings)
  for (int i = 0; i < model::kPlantStateSize; ++i) {
    EXPECT_TRUE(CompareNear(view[i], s.initial[i], 0.0, 1e-14)) << "state " << i;
  }
}

TEST(HostPlantTest, ControlViewRateIsKinematicallyConsistent) {
  // GIVEN the full vehicle in a moving, rotating state and its derivative at hover thrust
  Scenario s = LoadScenario(kFullHover);
  s.initial = {10.0, 0.4, 1.0, 2.0, -1.0, -0.7, 0.1, 0.3, -0.15, -0.2, 0.4, 0.25};
  const auto plant = MakeHostPlant(s);
  const auto x = plant->InitialState();
  model::PlantInput u;
  u.u1_N = 95.0;
  u.moment_Nm = {1.0, -2.0, 0.5};
  const HeldInput held = plant->Command(0.0, x.data(), u);
  std::vector<double> xdot(x.size());
  plant->Derivative(0.0, x.data(), held, {}, 0.0, xdot.data());
  // WHEN the view's rate is taken along that derivative
  const auto view = plant->ControlView(x.data());
  const auto rate = plant->ControlViewRate(x.data(), xdot.data());
  // THEN d/dt of each x1 is that channel's x2 (h, x, y: NED velocity; angles: Euler rates);
  // the central difference with step 1e-6 is exact to ~1e-9 here
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(CompareNear(rate[2 * i], view[2 * i + 1], 1e-8, 1e-9)) << model::ChannelName(i);
  }
}

TEST(HostPlantTest, FullVehicleCommandsGoThroughTheAllocation) {
  // GIVEN the full vehicle level at the initial state and a hover demand
  Scenario s = LoadScenario(kFullHover);
  s.initial = {10.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const auto plant = MakeHostPlant(s);
  const auto x = plant->InitialState();
  model::PlantInput u;
  u.u1_N = s.vehicle.mass_kg * s.vehicle.gravity_m_s2;
  u.moment_Nm = {2.0, -3.0, 0.5};
  // WHEN it is commanded
  const HeldInput h = plant->Command(0.0, x.data(), u);
  // THEN the allocation ran, achieved the feasible demand, and the rotors' force for the
  // commanded actuators has the demanded component along -z_b
  EXPECT_TRUE(h.allocated);
  EXPECT_TRUE(CompareNear(h.allocation_achieved[0], u.u1_N, 1e-9, 0.0));
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(CompareNear(h.observer_moment_Nm[i], u.moment_Nm[i], 1e-9, 1e-9)) << i;
  EXPECT_TRUE(CompareNear(-h.observer_force_body_N[2], u.u1_N, 1e-9, 0.0));
  // AND the control-oriented plant passes the input through untouched
  Scenario c = LoadScenario(kSourceDir + "/scenarios/paper_case1.toml");
  const auto cp = MakeHostPlant(c);
  const auto xc = cp->InitialState();
  const HeldInput hc = cp->Command(0.0, xc.data(), u);
  EXPECT_FALSE(hc.allocated);
  EXPECT_EQ(hc.control.u1_N, u.u1_N);
}

TEST(HostPlantTest, ObserversGetTheThrustAxisOrTheRotorForceOfTheCommandedOrMeasuredActuators) {
  // GIVEN the full vehicle at rest, its actuator states moved off the allocation's
  // commands as the lags would (rotors 5 % slower, tilts +3 / -2 deg), and a feasible demand
  using namespace model::full_state;
  const Scenario base = LoadScenario(kFullHover);
  model::PlantInput u;
  u.u1_N = base.vehicle.mass_kg * base.vehicle.gravity_m_s2;
  u.moment_Nm = {2.0, -3.0, 0.5};
  const double deg = std::acos(-1.0) / 180.0;
  const auto lagged = [&](std::vector<double> x) {
    for (int i = 0; i < 3; ++i) x[kRotor0 + i] *= 0.95;
    x[kTilt0] += 3 * deg;
    x[kTilt0 + 1] -= 2 * deg;
    return x;
  };
  // The plant's allocation (FromVehicle with the scenario's front pair; no transition) for
  // the forward map of the measured actuators.
  controller::AllocationConfig ac = controller::FromVehicle(base.vehicle);
  ac.front_pair = base.front_pair;
  const controller::ControlAllocator<double> alloc(ac);
  const auto rotors_of = [&](const std::array<double, 3>& w, const std::array<double, 2>& a) {
    model::ActuatorCommand c;
    c.rotor_speed_rad_s = w;
    c.tilt_rad = a;
    return model::CalcRotorWrench(base.vehicle, c);
  };
  struct Flown {
    HeldInput h;
    std::vector<double> x;
  };
  // (the plant keeps a reference to its scenario: each case's scenario outlives its plant)
  const auto command = [&](const Scenario& s, const model::PlantInput& in) {
    const auto plant = MakeHostPlant(s);
    // (the file's initial attitude: the observers' force is in the body frame, at rest)
    Flown f{{}, lagged(plant->InitialState())};
    f.h = plant->Command(0.0, f.x.data(), in);
    EXPECT_TRUE(f.h.allocated);
    return f;
  };

  // WHEN the observers get the thrust axis of the commanded actuators (the defaults)
  ASSERT_EQ(base.observer_feed.force, ObserverForce::kThrustAxis);
  ASSERT_EQ(base.observer_feed.actuators, ObserverActuators::kCommanded);
  {
    const Flown f = command(base, u);
    // THEN the force is (0, 0, -achieved thrust) and the moments the allocation's achieved
    const auto& h = f.h;
    EXPECT_EQ(h.observer_force_body_N[0], 0.0);
    EXPECT_EQ(h.observer_force_body_N[1], 0.0);
    EXPECT_EQ(h.observer_force_body_N[2], -h.allocation_achieved[0]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_moment_Nm[i], h.allocation_achieved[1 + i]) << i;
    EXPECT_TRUE(CompareNear(h.allocation_achieved[0], u.u1_N, 1e-9, 0.0));
  }
  // AND when the transition manager commands the tilt (30 deg), the x component is the
  // rotors' (the front pair's forward push, a controller input then) and y stays 0
  {
    model::PlantInput t = u;
    t.tilt_commanded = true;
    t.collective_tilt_rad = 30 * deg;
    const Flown f = command(base, t);
    const auto& h = f.h;
    const auto rotors = rotors_of(h.actuators.rotor_speed_rad_s, h.actuators.tilt_rad);
    EXPECT_EQ(h.collective_tilt_rad, 30 * deg);
    EXPECT_EQ(h.observer_force_body_N[0], rotors.force_N[0]);
    EXPECT_GT(h.observer_force_body_N[0], 0.25 * u.u1_N);  // ~u1 tan(30 deg) of the front pair's share
    EXPECT_EQ(h.observer_force_body_N[1], 0.0);
    EXPECT_EQ(h.observer_force_body_N[2], -h.allocation_achieved[0]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_moment_Nm[i], h.allocation_achieved[1 + i]) << i;
  }
  // WHEN they get the rotors' whole force of the commanded actuators
  {
    Scenario s = base;
    s.observer_feed.force = ObserverForce::kRotorForce;
    const Flown f = command(s, u);
    const auto& h = f.h;
    // THEN it is model::CalcRotorWrench of the commands, with the rear cant's side force
    // (T2 sin g3, ~12.6 N) and the thrust along -z_b as achieved (to rounding)
    const auto rotors = rotors_of(h.actuators.rotor_speed_rad_s, h.actuators.tilt_rad);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_force_body_N[i], rotors.force_N[i]) << i;
    EXPECT_GT(h.observer_force_body_N[1], 10.0);
    EXPECT_TRUE(CompareNear(-h.observer_force_body_N[2], h.allocation_achieved[0], 0.0, 1e-12));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_moment_Nm[i], h.allocation_achieved[1 + i]) << i;
  }
  // WHEN they get the thrust axis of the measured actuators (the states of x)
  {
    Scenario s = base;
    s.observer_feed.actuators = ObserverActuators::kMeasured;
    const Flown f = command(s, u);
    const auto& h = f.h;
    controller::AllocationOutput<double> states;
    for (int i = 0; i < 3; ++i) states.rotor_speed_rad_s[i] = f.x[kRotor0 + i];
    for (int i = 0; i < 2; ++i) states.tilt_rad[i] = f.x[kTilt0 + i];
    for (int i = 0; i < 2; ++i) states.elevon_rad[i] = f.x[kElevonL + i];
    const auto w = alloc.CalcProducedWrench(states, 0.0);  // at rest, no wind
    // THEN the force is (0, 0, -thrust) and the moments CalcProducedWrench of the states,
    // which the plant's own rotor model agrees with (to rounding), and which are not the
    // commands' (the lag: 10 % less thrust)
    EXPECT_EQ(h.observer_force_body_N[0], 0.0);
    EXPECT_EQ(h.observer_force_body_N[1], 0.0);
    EXPECT_EQ(h.observer_force_body_N[2], -w[0]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_moment_Nm[i], w[1 + i]) << i;
    const auto rotors = rotors_of(states.rotor_speed_rad_s, states.tilt_rad);
    EXPECT_TRUE(CompareNear(-rotors.force_N[2], w[0], 0.0, 1e-12));
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(CompareNear(rotors.moment_Nm[i], w[1 + i], 0.0, 1e-12)) << i;
    EXPECT_LT(w[0], 0.95 * h.allocation_achieved[0]);
  }
  // AND with the rotors' whole force: model::CalcRotorWrench of the states
  {
    Scenario s = base;
    s.observer_feed = {ObserverForce::kRotorForce, ObserverActuators::kMeasured};
    const Flown f = command(s, u);
    const auto& h = f.h;
    std::array<double, 3> w{};
    std::array<double, 2> a{};
    for (int i = 0; i < 3; ++i) w[i] = f.x[kRotor0 + i];
    for (int i = 0; i < 2; ++i) a[i] = f.x[kTilt0 + i];
    const auto rotors = rotors_of(w, a);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(h.observer_force_body_N[i], rotors.force_N[i]) << i;
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(CompareNear(h.observer_moment_Nm[i], rotors.moment_Nm[i], 0.0, 1e-12)) << i;
  }
}

TEST(HostPlantTest, FullVehicleFlightRunsAndReportsTheAllocation) {
  // GIVEN the full-vehicle hover circle cut to 2 s
  std::string text = ScenarioText(kFullHover);
  const std::string from = "duration_s = 12.0";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "duration_s = 2.0");
  // (the metric windows must lie inside the flight)
  const std::string window = "steady_state_after_s = 4.0";
  ASSERT_NE(text.find(window), std::string::npos);
  text.replace(text.find(window), window.size(), "steady_state_after_s = 1.0");
  const std::string observer = "observer_after_s = 2.0";
  ASSERT_NE(text.find(observer), std::string::npos);
  text.replace(text.find(observer), observer.size(), "observer_after_s = 1.0");
  const Scenario s = LoadScenarioFromString(text, "full_hover_2s.toml");
  // WHEN it is flown in sampled-data mode
  RunOptions opt;
  opt.mode = Mode::kSampled;
  const auto r = Simulate(s, opt);
  // THEN the integration completes, every sample carries the commanded collective tilt (0)
  // and the measured airspeed, and the first second stays inside every barrier
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  ASSERT_EQ(r.samples.size(), 201u);
  for (const auto& smp : r.samples) {
    EXPECT_EQ(smp.collective_tilt_rad, 0.0);
    EXPECT_GE(smp.airspeed_m_s, 0.0);
    if (smp.t <= 1.0) {
      for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(smp.e1_true[i]), s.kb[i]) << smp.t << " " << i;
    }
  }
}

/// Some channel's true |e1| reached kb (the statistic; verify/ decides what it means).
bool Crossed(const SimulationResult& r) {
  for (int i = 0; i < r.num_channels; ++i) {
    if (r.channels[i].first_violation_s) return true;
  }
  return false;
}

/// The largest true |e1|/kb over every channel from t = t0 on (the flight's barrier use).
double WorstUseFrom(const SimulationResult& r, const Scenario& s, double t0) {
  double worst = 0.0;
  for (const auto& smp : r.samples) {
    if (smp.t < t0) continue;
    for (int i = 0; i < r.num_channels; ++i) worst = std::max(worst, std::abs(smp.e1_true[i]) / s.kb[i]);
  }
  return worst;
}

/// The hover circle flown at a sample period (sampled-data) or continuously (period 0).
SimulationResult FlyHoverCircle(const Scenario& base, double period_s, const std::string& gains = "IAOBS_PAPER") {
  Scenario s = base;
  RunOptions opt;
  opt.gains = gains;
  opt.mode = period_s > 0 ? Mode::kSampled : Mode::kContinuous;
  if (period_s > 0) s.integration.sample_period_s = period_s;
  return Simulate(s, opt);
}

TEST(FullVehicleFindingTest, TheHoverCircleStaysInsideAndItsBarrierUseFallsAsTheSampleRateRises) {
  // GIVEN Case 1's circle on the full vehicle with the tilt held in rotor mode (doc 01 s8:
  // "stays inside every barrier"; issue 11's targets)
  const Scenario s = LoadScenario(kFullHover);
  // WHEN the paper's IAOBS_PAPER flies it sampled at 100, 200, 500 and 1000 Hz and continuously
  double previous = HUGE_VAL;
  for (const double period : {0.01, 0.005, 0.002, 0.001, 0.0}) {
    const auto r = FlyHoverCircle(s, period);
    ASSERT_TRUE(r.integration_ok) << period << ": " << r.integration_message;
    // THEN no true error reaches its barrier, the worst use after the first second is at
    // most 0.70 kb and the steady y RMS error (after 4 s) at most 0.1 m (measured: 0.51,
    // 0.47, 0.46, 0.46, 0.46 kb, all on altitude; y RMS 0.054 m)
    EXPECT_FALSE(Crossed(r)) << period;
    const double worst = WorstUseFrom(r, s, 1.0);
    EXPECT_LE(worst, 0.70) << period;
    ASSERT_TRUE(r.channels[model::kY].rms_error_steady.has_value());
    EXPECT_LE(*r.channels[model::kY].rms_error_steady, 0.1) << period;
    // AND the barrier use does not grow as the rate rises (allowance 1e-3 kb: the
    // integration tolerance's effect: the budget's reruns differ by about 1e-5 kb)
    EXPECT_LE(worst, previous + 1e-3) << period;
    previous = worst;
  }
}

TEST(FullVehicleFindingTest, BsStaysInsideTheHoverCircleInContinuousMode) {
  // GIVEN the same circle, WHEN the classic backstepping set flies it continuously
  const Scenario s = LoadScenario(kFullHover);
  const auto r = FlyHoverCircle(s, 0.0, "BS");
  // THEN it stays inside every barrier (measured: worst 0.63 kb, the initial altitude error)
  ASSERT_TRUE(r.integration_ok) << r.integration_message;
  EXPECT_FALSE(Crossed(r));
}

TEST(FullVehicleFindingTest, EachReplacedMechanismBringsTheFailureBack) {
  // GIVEN the hover circle, which the defaults fly inside every barrier
  const Scenario s = LoadScenario(kFullHover);
  // WHEN the front pair gets equal and opposite tilt offsets again: a roll moment then
  // makes a body x force, which with the cant's side force from pitch closes the
  // pitch -> y -> roll -> x -> pitch loop
  Scenario equal = s;
  equal.front_pair = controller::FrontPairRule::kEqualTilts;
  // THEN the continuous loop leaves a barrier (measured: y 3.0 kb)
  EXPECT_TRUE(Crossed(FlyHoverCircle(equal, 0.0)));
  // AND WHEN the thrust may rise for roll and pitch (airmode roll_pitch), the 100 Hz loop
  // leaves its altitude barrier and then every other (measured: yaw 10 kb by 3.5 s)
  Scenario airmode = s;
  airmode.airmode = controller::Airmode::kRollPitch;
  EXPECT_TRUE(Crossed(FlyHoverCircle(airmode, 0.01)));
  // AND WHEN the observers are told the rotors' whole force, the rear cant's side force is
  // never estimated, so never cancelled: inside, but y rides 0.44 m off (doc 01 s6's
  // definition gives 0.054 m)
  Scenario rotor_force = s;
  rotor_force.observer_feed.force = ObserverForce::kRotorForce;
  const auto rf = FlyHoverCircle(rotor_force, 0.0);
  EXPECT_FALSE(Crossed(rf));
  ASSERT_TRUE(rf.channels[model::kY].rms_error_steady.has_value());
  EXPECT_GT(*rf.channels[model::kY].rms_error_steady, 0.3);
}

TEST(FullVehicleFindingTest, ADivergingFlightStopsOnceItHasFailed) {
  // GIVEN the paper's 0 -> 90 deg tilt schedule on the full vehicle (doc 01 s8: it cannot be
  // flown), in continuous mode, where the integrator would crawl through the divergence
  const Scenario s = LoadScenario(kSourceDir + "/scenarios/paper_case1_full.toml");
  RunOptions opt;
  opt.mode = Mode::kContinuous;
  // WHEN flown
  const auto r = Simulate(s, opt);
  // THEN it fails, stops once an error passes divergence_stop_ratio kb (default 10), and the
  // recording ends there
  EXPECT_TRUE(Crossed(r));
  ASSERT_TRUE(r.diverged_at_s.has_value());
  EXPECT_LT(*r.diverged_at_s, s.duration_s);
  EXPECT_EQ(r.samples.back().t, *r.diverged_at_s);
  double worst = 0;
  for (int i = 0; i < 6; ++i) worst = std::max(worst, r.channels[i].max_barrier_ratio);
  EXPECT_GT(worst, s.divergence_stop_ratio);
}

}  // namespace
}  // namespace tricert::sim
