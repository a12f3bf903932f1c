// Tests of verify/flight_attainability.h: a flight's commanded moments against the
// attainable moment set of its vehicle.

#include "verify/flight_attainability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace tricert::verify {
namespace {

sim::SimulationResult Fly(const std::string& name) {
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/" + name);
  sim::RunOptions o;
  o.mode = sim::Mode::kSampled;
  o.gains = "IAOBS_PAPER";  // the paper's set; the full-vehicle tuning (IAOBS) stays inside the set from the start
  return sim::Simulate(s, o);
}

TEST(FlightAttainabilityTest, FullVehicleCase1AsksForMomentsTheRotorsCannotGiveAtFirst) {
  // GIVEN Case 1 on the full vehicle: its first second demands up to ~50 N m (doc 01 s8)
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1_full.toml");
  const sim::SimulationResult r = Fly("paper_case1_full.toml");
  const TrajectoryAttainability a = CheckFlightAttainability(s, r);
  // THEN one margin per sample, some of them negative in the first second, and the time
  // outside is the count of those samples times the 10 ms period
  ASSERT_EQ(a.samples.size(), r.samples.size());
  ASSERT_TRUE(a.first_outside_s.has_value());
  EXPECT_LT(*a.first_outside_s, 1.0);
  EXPECT_LT(a.worst_margin_Nm, -5.0);
  EXPECT_NEAR(a.time_outside_s, 0.01 * static_cast<double>(a.samples_outside), 1e-9);
  // and a sample's margin is that of the set built at its own operating point
  const auto& k = a.samples[static_cast<std::size_t>(std::llround(a.worst_margin_t_s / 0.01))];
  const sim::Sample& smp = r.samples[static_cast<std::size_t>(std::llround(a.worst_margin_t_s / 0.01))];
  const AttainableMomentSet set(s.vehicle, {smp.collective_tilt_rad, smp.u1_N, smp.airspeed_m_s});
  EXPECT_NEAR(k.margin_Nm, set.SignedDistance(smp.moment_Nm), 1e-2);
}

TEST(FlightAttainabilityTest, Case2StaysInside) {
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2.toml");
  const TrajectoryAttainability a = CheckFlightAttainability(s, Fly("paper_case2.toml"));
  EXPECT_EQ(a.samples_outside, 0u);
  EXPECT_GT(a.worst_margin_Nm, 0.0);
  EXPECT_FALSE(a.first_outside_s.has_value());
}

TEST(FlightAttainabilityTest, AFlightWithoutSamplesIsRefused) {
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2.toml");
  EXPECT_THROW(CheckFlightAttainability(s, sim::SimulationResult{}), std::invalid_argument);
}

}  // namespace
}  // namespace tricert::verify
