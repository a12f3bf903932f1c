// The closed loop's observer input on the full vehicle (issue 11): at every sample of a
// flight the observers are told the input as doc 01 s6 defines it.

#include "sim/closed_loop.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "common/errors.h"
#include "controller/attitude_reference.h"
#include "model/full_plant.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"
#include "sim/simulate.h"

namespace tricert::sim {
namespace {

using testing::CompareNear;
using testing::kSourceDir;

const std::string kFullHover = kSourceDir + "/scenarios/paper_case1_full_hover.toml";

/// Flies the scenario's sampled-data loop as sim/simulate.cc does (output at the sample,
/// held over it, controller advanced by forward Euler) and calls check(y, out, held) at
/// every sample.
template <typename Check>
int FlySampled(const Scenario& s, double duration_s, Check check) {
  ClosedLoop loop(s, "", s.seed);
  const HostPlant& plant = loop.plant();
  const HostController& ctrl = loop.controller();
  const double dt = s.integration.sample_period_s;
  std::vector<double> x = plant.InitialState();
  std::vector<double> z(static_cast<std::size_t>(ctrl.num_states()));
  ctrl.InitialState(loop.Measure(0, plant.ControlView(x.data())), loop.ReferenceAt(0.0), z.data());
  ClosedLoop::SampledPlant sys(loop);
  IntegratorOptions opt;
  opt.dense_output = false;
  auto integ = MakeArkodeErk(sys, plant.size(), 0.0, x.data(), "dormand_prince", opt);
  const auto n = static_cast<std::int64_t>(std::llround(duration_s / dt));
  for (std::int64_t k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) * dt;
    const auto y = loop.Measure(k, plant.ControlView(x.data()));
    auto out = ctrl.CalcOutput(y, loop.ReferenceAt(tk), z.data());
    sys.held_input = loop.Hold(k, tk, x.data(), y, &out);
    check(y, out, sys.held_input);
    ctrl.Advance(dt, out, z.data());
    loop.set_segment(k);
    if (k > 0) integ->Restart(tk, x.data());
    integ->AdvanceTo(tk + dt, x.data(), tk + dt);
  }
  return static_cast<int>(n);
}

TEST(ObserverInputTest, IsDoc01sDefinitionAtEverySampleOfTheHoverCircle) {
  // GIVEN the full-vehicle hover circle with its default observer input (thrust_axis,
  // commanded actuators), whose rear cant pushes sideways with 12.6 N in hover
  const Scenario s = LoadScenario(kFullHover);
  ASSERT_EQ(s.observer_feed.force, ObserverForce::kThrustAxis);
  const controller::ControllerConfig c = s.ControllerFor(s.Gains(""));
  const double m = c.mass_kg, g = c.gravity_m_s2;
  const auto& j = c.inertia_kg_m2;
  int side_force_samples = 0;
  // WHEN it is flown for 4 s at 100 Hz (through the initial transient, with saturation)
  const int n = FlySampled(s, 4.0, [&](const controller::Measurement<double>& y,
                                       const controller::ControllerOutput<double>& out, const HeldInput& h) {
    ASSERT_TRUE(h.allocated);
    // THEN the position observers' known input is doc 01 s6's: the thrust u1 the
    // allocation achieved along -z_b, its direction from the MEASURED attitude,
    //   v_h = cos(phi) cos(theta) u1 / m - g,  v_x = (u1 / m) ux,  v_y = (u1 / m) uy
    const double u1 = h.allocation_achieved[0];
    double ux = 0, uy = 0;
    controller::ThrustDirectionOf(y[6], y[8], y[10], &ux, &uy);
    const double tol = 1e-12 * (1.0 + u1 / m);
    EXPECT_TRUE(CompareNear(out.v_applied[0], std::cos(y[6]) * std::cos(y[8]) * u1 / m - g, 1e-12, tol));
    EXPECT_TRUE(CompareNear(out.v_applied[1], u1 / m * ux, 1e-12, tol));
    EXPECT_TRUE(CompareNear(out.v_applied[2], u1 / m * uy, 1e-12, tol));
    // AND the attitude observers' is the moment the allocation achieved over the inertia
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(CompareNear(out.v_applied[3 + i], h.allocation_achieved[1 + i] / j[i], 1e-12, 1e-12)) << i;
    }
    // AND what no controller input commands is left out: the rotors push sideways (the
    // rear cant, ~12.6 N in hover), the observers' force has no side component
    EXPECT_EQ(h.observer_force_body_N[1], 0.0);
    if (std::abs(model::CalcRotorWrench(s.vehicle, h.actuators).force_N[1]) > 5.0) ++side_force_samples;
  });
  EXPECT_EQ(n, 400);
  EXPECT_GT(side_force_samples, n / 2);
}

// ---- The sensor and actuator models of [noise] (NoiseConfig) ----

/// A made-up true state of sample k: every component different and moving.
model::PlantState TrueState(std::int64_t k) {
  model::PlantState x;
  for (int i = 0; i < 12; ++i) x[i] = 0.0123 * (i + 1) * static_cast<double>(k) + 0.001 * i - 0.02;
  return x;
}

TEST(SensorModelTest, BiasQuantisationAndDelayAppearInTheMeasurementExactly) {
  // GIVEN the noise-free Case 1 (cascade) with a bias per group, a quantum per group and a
  // measurement delay of 3 samples
  Scenario s = LoadScenario(testing::kCase1);
  auto& n = s.noise;
  n.position_bias_m = 0.011;
  n.velocity_bias_m_s = -0.02;
  n.attitude_bias_rad = 0.003;
  n.rate_bias_rad_s = -0.004;
  n.position_quantum_m = 0.05;
  n.velocity_quantum_m_s = 0.02;
  n.attitude_quantum_rad = 0.001;
  n.rate_quantum_rad_s = 0.01;
  n.measurement_delay_samples = 3;
  ASSERT_TRUE(n.SampledSensor());
  ASSERT_TRUE(s.RestartsEverySample());
  const ClosedLoop loop(s, "", s.seed);
  const std::array<double, 4> bias = {0.011, -0.02, 0.003, -0.004}, q = {0.05, 0.02, 0.001, 0.01};
  const auto group = [](int i) { return i < 6 ? i % 2 : 2 + i % 2; };  // h, h', ..., phi, phi', ...
  for (std::int64_t k = 0; k < 12; ++k) {
    // WHEN the measurement of sample k is taken from the true state of sample k
    const auto y = loop.Measure(k, TrueState(k));
    // THEN it is the reading of sample max(k - 3, 0): q round((x + bias) / q), per component
    const model::PlantState x = TrueState(std::max<std::int64_t>(k - 3, 0));
    for (int i = 0; i < 12; ++i) {
      const int g = group(i);
      const double expected = q[g] * std::round((x[i] + bias[g]) / q[g]);
      ASSERT_EQ(y[i], expected) << "sample " << k << " component " << i;
    }
    // AND asking again for sample k (the continuous right-hand side does, with the state
    // inside the interval) returns the same held reading, whatever the state
    const auto again = loop.Measure(k, TrueState(k + 100));
    for (int i = 0; i < 12; ++i) ASSERT_EQ(std::bit_cast<std::uint64_t>(again[i]), std::bit_cast<std::uint64_t>(y[i]));
  }
  // AND skipping a sample is a caller's error, not a silently stale reading
  EXPECT_THROW((void)loop.Measure(14, TrueState(14)), std::logic_error);
}

TEST(SensorModelTest, InputBiasesAreAddedToTheCommand) {
  // GIVEN Case 1 with input biases on u1 and the moments
  Scenario s = LoadScenario(testing::kCase1);
  s.noise.u1_bias_N = 1.5;
  s.noise.moment_bias_Nm = {0.1, -0.2, 0.05};
  const ClosedLoop loop(s, "", s.seed);
  controller::ControllerOutput<double> out{};
  out.u1_N = 90.0;
  out.moment_Nm = {1.0, 2.0, 3.0};
  // WHEN the applied input of a sample is formed
  const model::PlantInput u = loop.AppliedInput(5, out);
  // THEN each bias is added to its command
  EXPECT_EQ(u.u1_N, 90.0 + 1.5);
  EXPECT_EQ(u.moment_Nm[0], 1.0 + 0.1);
  EXPECT_EQ(u.moment_Nm[1], 2.0 - 0.2);
  EXPECT_EQ(u.moment_Nm[2], 3.0 + 0.05);
}

TEST(SensorModelTest, ZeroNewFieldsFlyBitIdenticalToTheScenarioWithoutThem) {
  // GIVEN the noisy Case 2 as shipped, and with every new [noise] field written as 0
  const Scenario shipped = LoadScenario(testing::kCase2);
  const Scenario zeros = LoadScenarioFromString(
      testing::ReadTextWithLine(testing::kCase2, "[noise]",
                                "[noise]\nvelocity_bias_m_s = 0.0\nu1_bias_N = 0.0\nux_bias = 0.0\nuy_bias = 0.0\n"
                                "position_quantum_m = 0.0\nvelocity_quantum_m_s = 0.0\nmeasurement_delay_samples = 0\n"),
      "case2_zeros.toml");
  ASSERT_FALSE(zeros.noise.SampledSensor());
  for (Mode mode : {Mode::kSampled, Mode::kContinuous}) {
    SCOPED_TRACE(ModeName(mode));
    RunOptions o;
    o.mode = mode;
    o.record = true;
    // WHEN both fly (continuous: a sampled sensor would change where the integration restarts)
    const SimulationResult a = Simulate(shipped, o), b = Simulate(zeros, o);
    // THEN every recorded state and input is bit-identical, and so is the integration's work
    ASSERT_EQ(a.samples.size(), b.samples.size());
    EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
      for (int i = 0; i < 12; ++i) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.samples[k].x[i]), std::bit_cast<std::uint64_t>(b.samples[k].x[i])) << k;
      }
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.samples[k].e1_meas[0]), std::bit_cast<std::uint64_t>(b.samples[k].e1_meas[0]));
    }
  }
}

TEST(SensorModelTest, BadValuesNameFieldValueAndRange) {
  struct Case { std::string from, to, says; };
  const std::vector<Case> cases = {
      {"[noise]", "[noise]\nmeasurement_delay_samples = 101", "noise.measurement_delay_samples = 101: expected an integer in [0, 100]"},
      {"[noise]", "[noise]\nposition_quantum_m = -0.1", "noise.position_quantum_m = -0.1 m: expected a value in [0, 1] m"},
      {"[noise]", "[noise]\nvelocity_bias_m_s = 20.0", "noise.velocity_bias_m_s = 20 m/s: expected a value in [-10, 10] m/s"},
      {"[noise]", "[noise]\nattitude_bias_rad = 0.01", "noise.attitude_bias_rad"},  // position-only: no attitude
      {"[noise]", "[noise]\nmx_bias_Nm = 0.01", "noise.mx_bias_Nm"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    std::string m = "(no error)";
    try {
      LoadScenarioFromString(testing::ReadTextWithLine(testing::kCase2, c.from, c.to), "noise.toml");
    } catch (const ConfigError& e) {
      m = e.what();
    }
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
    EXPECT_NE(m.find("noise.toml:"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace tricert::sim
