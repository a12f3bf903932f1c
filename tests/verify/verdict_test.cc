// Tests of verify/verdict.h: the verdict order, Decide over the required requirements and
// the --require filter.

#include "verify/verdict.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/errors.h"

namespace tricert::verify {
namespace {

Requirement Req(const std::string& id, Verdict v) {
  Requirement q;
  q.id = id;
  q.verdict = v;
  return q;
}

TEST(VerdictTest, WorstOrdersPassNotRunInconclusiveFail) {
  EXPECT_EQ(Worst(Verdict::kPass, Verdict::kPass), Verdict::kPass);
  EXPECT_EQ(Worst(Verdict::kPass, Verdict::kNotRun), Verdict::kNotRun);
  EXPECT_EQ(Worst(Verdict::kInconclusive, Verdict::kNotRun), Verdict::kInconclusive);
  EXPECT_EQ(Worst(Verdict::kInconclusive, Verdict::kFail), Verdict::kFail);
  EXPECT_EQ(Worst(Verdict::kFail, Verdict::kPass), Verdict::kFail);
  EXPECT_STREQ(VerdictName(Verdict::kNotRun), "not_run");
  EXPECT_STREQ(VerdictName(Verdict::kInconclusive), "inconclusive");
}

TEST(VerdictTest, DecideIsTheWorstOfTheRequiredOnly) {
  // GIVEN a failing ATTAIN among passing barriers
  std::vector<Requirement> r = {Req("BLF-roll", Verdict::kPass), Req("BLF-x", Verdict::kPass),
                                Req("ATTAIN", Verdict::kFail), Req("INT-BUDGET", Verdict::kInconclusive)};
  // WHEN every requirement decides THEN the flight fails
  EXPECT_EQ(Decide(r), Verdict::kFail);
  // WHEN only the barriers decide THEN it passes
  ApplyFilter(RequirementFilter::Parse("BLF"), &r);
  EXPECT_EQ(Decide(r), Verdict::kPass);
  EXPECT_FALSE(r[2].required);
  // WHEN the barriers and the budget decide THEN it is inconclusive
  ApplyFilter(RequirementFilter::Parse("BLF, INT-BUDGET"), &r);
  EXPECT_EQ(Decide(r), Verdict::kInconclusive);
  // AND an exact id selects one channel
  ApplyFilter(RequirementFilter::Parse("BLF-x"), &r);
  EXPECT_FALSE(r[0].required);
  EXPECT_TRUE(r[1].required);
  // AND nothing required is a pass (vacuous), "all" restores every requirement
  EXPECT_EQ(Decide({}), Verdict::kPass);
  ApplyFilter(RequirementFilter::Parse("all"), &r);
  EXPECT_EQ(Decide(r), Verdict::kFail);
}

TEST(VerdictTest, ARequiredCheckThatDidNotRunIsNeverAPass) {
  EXPECT_EQ(Decide({Req("BLF-roll", Verdict::kPass), Req("ATTAIN", Verdict::kNotRun)}), Verdict::kNotRun);
}

TEST(VerdictTest, AFamilyDoesNotSelectAnotherFamilysPrefix) {
  const RequirementFilter f = RequirementFilter::Parse("INT-BUDGET");
  EXPECT_TRUE(f.Selects("INT-BUDGET"));
  EXPECT_FALSE(f.Selects("INT-BUDGET-x"));
  EXPECT_FALSE(f.Selects("BLF-roll"));
}

TEST(VerdictTest, AnUnknownRequirementIsAConfigErrorNamingTheAcceptedIds) {
  for (const char* bad : {"", "BLF,", "blf", "BLF-wing", "LYAP-", "ATTAIN-roll", "all,BLF"}) {
    try {
      (void)RequirementFilter::Parse(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("--require"), std::string::npos) << m;
      EXPECT_NE(m.find("INT-BUDGET"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace tricert::verify
