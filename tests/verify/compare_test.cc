// Tests of verify/compare: every controller of a scenario flies the same flight and gets the
// same metrics; the paper's Case 1 claim (IAOBS better than BS and PID) on the
// control-oriented model.

#include "verify/compare.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "tests/common/files.h"

namespace tricert::verify {
namespace {

using tricert::testing::kCase1;

TEST(CompareTest, FliesEveryControllerOfTheScenarioInOrder) {
  // GIVEN Case 1, which defines IAOBS_PAPER and BS inline, IAOBS in its gain file and a
  // [pid] table
  const sim::Scenario s = sim::LoadScenario(kCase1);
  ASSERT_EQ(s.ControllerNames(), (std::vector<std::string>{"IAOBS_PAPER", "BS", "IAOBS", "PID"}));
  // WHEN the four are compared in sampled-data mode over the steady state (t >= 4 s)
  sim::RunOptions opt;
  opt.mode = sim::Mode::kSampled;
  CheckOptions check;
  check.compare_modes = false;
  check.attainability = false;
  const Comparison c = CompareControllers(s, opt, {}, 4.0, check);
  // THEN there is one flight and one metrics row set per controller, in order, all inside
  // their barriers, with the metrics window starting at 4 s
  ASSERT_EQ(c.flights.size(), 4u);
  ASSERT_EQ(c.metrics.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(c.flights[i].result.gains, s.ControllerNames()[i]);
    EXPECT_EQ(c.metrics[i].controller, s.ControllerNames()[i]);
    EXPECT_EQ(BarrierVerdict(c.flights[i]), Verdict::kPass) << c.flights[i].result.gains;
    EXPECT_NEAR(c.metrics[i].t0, 4.0, 1e-9);
  }
  // AND the paper's steady-state claim holds on this model: its IAOBS_PAPER has a smaller x
  // and y RMS than BS and PID (measured: x 0.0445 IAOBS_PAPER, 0.0836 BS, 0.079 PID; y 0.050,
  // 0.0965, 0.084 m), and so has the tool-tuned IAOBS
  for (std::size_t tuned : {0u, 2u}) {
    for (int ch : {model::kX, model::kY}) {
      const double ia = c.metrics[tuned].channels[ch].rms;
      EXPECT_LT(ia, c.metrics[1].channels[ch].rms) << c.metrics[tuned].controller << " " << model::ChannelName(ch);
      EXPECT_LT(ia, c.metrics[3].channels[ch].rms) << c.metrics[tuned].controller << " " << model::ChannelName(ch);
    }
  }
}

TEST(CompareTest, AWindowPastTheFlightIsRefusedBeforeFlying) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  EXPECT_THROW(CompareControllers(s, {}, {}, s.duration_s), ConfigError);
  EXPECT_THROW(CompareControllers(s, {}, {}, 1e9), ConfigError);
  EXPECT_THROW(CompareControllers(s, {}, {}, std::nan("")), ConfigError);
}

TEST(CompareTest, PidIsSelectedByNameOnlyWhenTheScenarioHasOne) {
  // GIVEN Case 1 (with [pid]) WHEN "PID" is flown THEN it is the PID baseline
  const sim::Scenario s = sim::LoadScenario(kCase1);
  sim::RunOptions opt;
  opt.gains = "PID";
  const auto r = sim::Simulate(s, opt);
  EXPECT_EQ(r.gains, "PID");
  EXPECT_TRUE(r.integration_ok);
  // AND a scenario without [pid] refuses the name, listing its gain sets
  sim::Scenario no_pid = s;
  no_pid.pid.reset();
  EXPECT_THROW(sim::Simulate(no_pid, opt), ConfigError);
}

}  // namespace
}  // namespace tricert::verify
