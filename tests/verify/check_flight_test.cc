// Tests of verify/check_flight.h: the one checked-flight pipeline, its requirements and the
// one verdict, on the shipped scenarios.

#include "verify/check_flight.h"

#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "reports/run_writer.h"
#include "reports/verdict.h"
#include "tests/common/files.h"

namespace tricert::verify {
namespace {

using ::tricert::testing::kCase1;
using ::tricert::testing::kCase2;

const Requirement* Find(const CheckedFlight& f, const std::string& id) {
  for (const Requirement& q : f.requirements) {
    if (q.id == id) return &q;
  }
  return nullptr;
}

sim::RunOptions Sampled(const std::string& gains) {
  sim::RunOptions o;
  o.gains = gains;
  o.mode = sim::Mode::kSampled;
  return o;
}

TEST(CheckFlightTest, Case1IaobsFailsOnAttainabilityUnlessTheUserRequiresOnlyTheBarriers) {
  // GIVEN Case 1 with the tool-tuned IAOBS or the paper's IAOBS_PAPER (with either, the first
  // second asks for moments beyond the rotors, doc 01 s8: the start is off the reference)
  const sim::Scenario s = sim::LoadScenario(kCase1);
  for (const char* gains : {"IAOBS", "IAOBS_PAPER"}) {
  SCOPED_TRACE(gains);
  // WHEN checked with every requirement THEN the flight's verdict is fail, from ATTAIN
  const CheckedFlight all = CheckFlight(s, Sampled(gains));
  EXPECT_EQ(all.verdict, Verdict::kFail);
  ASSERT_NE(Find(all, "ATTAIN"), nullptr);
  EXPECT_EQ(Find(all, "ATTAIN")->verdict, Verdict::kFail);
  EXPECT_EQ(BarrierVerdict(all), Verdict::kPass);
  EXPECT_EQ(ExitCode(all.verdict), 1);
  // AND the reasons name it first
  ASSERT_FALSE(all.reasons.empty());
  EXPECT_EQ(all.reasons.front().rfind("ATTAIN fail", 0), 0u) << all.reasons.front();
  // WHEN only the barriers and the budget decide THEN it passes, ATTAIN still reported
  CheckOptions c;
  c.require = RequirementFilter::Parse("BLF,INT-BUDGET");
  const CheckedFlight some = CheckFlight(s, Sampled(gains), c);
  EXPECT_EQ(some.verdict, Verdict::kPass);
  EXPECT_EQ(ExitCode(some.verdict), 0);
  EXPECT_EQ(Find(some, "ATTAIN")->verdict, Verdict::kFail);
  EXPECT_FALSE(Find(some, "ATTAIN")->required);
  }
}

TEST(CheckFlightTest, Case2PassesEveryRequirement) {
  const sim::Scenario s = sim::LoadScenario(kCase2);
  CheckOptions c;
  c.compare_modes = false;
  for (const char* gains : {"IAOBS", "IAOBS_PAPER"}) {
    SCOPED_TRACE(gains);
    const CheckedFlight f = CheckFlight(s, Sampled(gains), c);
    for (const Requirement& q : f.requirements) EXPECT_EQ(q.verdict, Verdict::kPass) << q.id << ": " << q.summary;
    EXPECT_EQ(f.verdict, Verdict::kPass);
    EXPECT_EQ(f.envelopes.size(), 3u);
    EXPECT_EQ(Find(f, "TRANS"), nullptr);  // no transition: not applicable, absent
  }
}

TEST(CheckFlightTest, SwitchedOffChecksAreNotRunAndNotApplicableOnesAbsent) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  CheckOptions c;
  c.integration_budget = false;
  c.attainability = false;
  const CheckedFlight f = CheckFlight(s, Sampled("PID"), c);
  EXPECT_EQ(Find(f, "INT-BUDGET")->verdict, Verdict::kNotRun);
  EXPECT_EQ(Find(f, "ATTAIN")->verdict, Verdict::kNotRun);
  EXPECT_EQ(Find(f, "LYAP-roll"), nullptr);
  EXPECT_EQ(Find(f, "GAIN-roll"), nullptr);
  EXPECT_TRUE(f.envelopes.empty());
  EXPECT_EQ(f.verdict, Verdict::kNotRun);
  EXPECT_EQ(ExitCode(f.verdict), 3);
}

TEST(CheckFlightTest, TheBarrierVerdictIsTheWorstBlfAndCrossingsAreFailures) {
  // GIVEN Case 1 with a roll barrier the flight must cross (kb below the initial error's
  // transient: the pitch channel uses 0.31 kb, so a tenth of kb is crossed)
  sim::Scenario s = sim::LoadScenario(kCase1);
  s.kb[4] *= 0.1;
  CheckOptions c;
  c.integration_budget = false;
  c.attainability = false;
  const CheckedFlight f = CheckFlight(s, Sampled("IAOBS_PAPER"), c);
  EXPECT_TRUE(AnyBarrierCrossed(f.result));
  EXPECT_EQ(Find(f, "BLF-pitch")->verdict, Verdict::kFail);
  EXPECT_EQ(BarrierVerdict(f), Verdict::kFail);
  EXPECT_EQ(f.verdict, Verdict::kFail);
}


TEST(CheckFlightTest, TheChecksAtOnceGiveTheSameOutputsBitForBitAsOneAfterAnother) {
  // GIVEN Case 1 with every check and the other mode: five tasks beside the flight (the
  // attainability check, three reruns, the envelopes)
  const sim::Scenario s = sim::LoadScenario(kCase1);
  CheckOptions c;
  c.compare_modes = true;
  // WHEN checked one task after another and on two threads
  c.threads = 1;
  const CheckedFlight one = CheckFlight(s, Sampled("IAOBS"), c);
  c.threads = 2;
  const CheckedFlight two = CheckFlight(s, Sampled("IAOBS"), c);
  // THEN result.json (every number at 17 digits: the budget, the envelopes, the
  // attainability margins, the requirements and reasons) and trajectory.csv are the same,
  // apart from the wall time
  ASSERT_TRUE(one.budget && one.budget->other_mode && one.attainability);
  auto a = reports::ResultJson(s, one), b = reports::ResultJson(s, two);
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
  auto va = reports::VerdictJson(s, one), vb = reports::VerdictJson(s, two);
  va["run"].erase("wall_time_s");
  vb["run"].erase("wall_time_s");
  EXPECT_EQ(va.dump(), vb.dump());
  EXPECT_TRUE(reports::TrajectoryCsv(s, one) == reports::TrajectoryCsv(s, two));
  EXPECT_EQ(one.verdict, two.verdict);
}

}  // namespace
}  // namespace tricert::verify
