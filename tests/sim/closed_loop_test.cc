// The closed loop's observer input on the full vehicle (issue 11): at every sample of a
// flight the observers are told the input as doc 01 s6 defines it.

#include "sim/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "controller/attitude_reference.h"
#include "model/full_plant.h"
#include "tests/common/compare.h"
#include "tests/common/files.h"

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

}  // namespace
}  // namespace tricert::sim
