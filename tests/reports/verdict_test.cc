// Tests of reports/verdict.h: the verdict document renders the checked flight's
// requirements (verify/check_flight.h) with their evidence, on real flights.

#include "reports/verdict.h"

#include "verify/check_flight.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace tricert::reports {
namespace {

using json = nlohmann::ordered_json;

const std::string kCase1 = std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case1.toml";

const json& Find(const json& doc, const std::string& id) {
  for (const auto& q : doc["requirements"]) {
    if (q["id"] == id) return q;
  }
  ADD_FAILURE() << "no requirement " << id;
  static const json none;
  return none;
}

verify::CheckedFlight Fly(const sim::Scenario& s, const std::string& gains, const verify::CheckOptions& c = {}) {
  sim::RunOptions o;
  o.gains = gains;
  o.mode = sim::Mode::kSampled;
  return verify::CheckFlight(s, o, c);
}

TEST(VerdictTest, IaobsPaperCase1PassesEveryRequirementButAttainabilityWithEvidence) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  const auto f = Fly(s, "IAOBS_PAPER");
  const json j = VerdictJson(s, f);
  EXPECT_EQ(j["schema"], kVerdictSchema);
  std::set<std::string> ids;
  for (const auto& q : j["requirements"]) {
    ids.insert(q["id"].get<std::string>());
    EXPECT_TRUE(q.contains("requires") && q.contains("source") && q.contains("evidence") && q.contains("summary"))
        << q["id"];
    EXPECT_EQ(q["required"], true);
    // THEN everything passes but ATTAIN: the first second's ~50 N m of moment demand is
    // beyond what the vehicle's rotors can give (doc 01 s8), so the document fails
    EXPECT_EQ(q["verdict"], q["id"] == "ATTAIN" ? "fail" : "pass") << q.dump(2);
  }
  EXPECT_LT(Find(j, "ATTAIN")["evidence"]["worst_margin_t_s"].get<double>(), 1.0);
  EXPECT_LT(Find(j, "ATTAIN")["evidence"]["worst_margin_Nm"].get<double>(), -10.0);
  for (const char* ch : {"altitude", "x", "y", "roll", "pitch", "yaw"}) {
    for (const char* kind : {"BLF-", "LYAP-", "GAIN-"}) EXPECT_EQ(ids.count(std::string(kind) + ch), 1u) << kind << ch;
  }
  EXPECT_EQ(ids.count("INT-BUDGET"), 1u);
  EXPECT_EQ(ids.count("ALLOC"), 1u);
  EXPECT_EQ(ids.count("ATTAIN"), 1u);
  EXPECT_EQ(j["verdict"], "fail");
  // the evidence is the run's: the roll barrier's margin and the budget's required margin
  const json& roll = Find(j, "BLF-roll")["evidence"];
  EXPECT_EQ(roll["max_abs_error"].get<double>(), f.result.channels[3].max_abs_error);
  EXPECT_LT(roll["required_margin"].get<double>(), roll["margin"].get<double>());
  EXPECT_EQ(Find(j, "GAIN-roll")["evidence"]["binding"], "l - 1");
  EXPECT_FALSE(j["run"]["hash"].get<std::string>().empty());
  EXPECT_TRUE(j["provenance"]["dependencies"].contains("sundials"));
}

TEST(VerdictTest, BsGainsFailTheGainConditionsAndSoTheDocument) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  verify::CheckOptions c;
  c.attainability = false;
  const json j = VerdictJson(s, Fly(s, "BS", c));
  // THEN every GAIN fails on l = 1 (rho = 0), while the barriers pass: the document fails
  for (const char* ch : {"altitude", "roll", "yaw"}) {
    EXPECT_EQ(Find(j, std::string("GAIN-") + ch)["verdict"], "fail");
    EXPECT_EQ(Find(j, std::string("GAIN-") + ch)["evidence"]["rho"].get<double>(), 0.0);
    EXPECT_EQ(Find(j, std::string("BLF-") + ch)["verdict"], "pass");
  }
  EXPECT_EQ(j["verdict"], "fail");
}

TEST(VerdictTest, PidHasNoLyapunovOrGainRequirementsAndASwitchedOffCheckIsNotRun) {
  const sim::Scenario s = sim::LoadScenario(kCase1);
  verify::CheckOptions c;
  c.integration_budget = false;
  c.attainability = false;
  const json j = VerdictJson(s, Fly(s, "PID", c));
  for (const auto& q : j["requirements"]) {
    const std::string id = q["id"];
    EXPECT_TRUE(id.rfind("LYAP-", 0) != 0 && id.rfind("GAIN-", 0) != 0) << id;
  }
  EXPECT_EQ(Find(j, "INT-BUDGET")["verdict"], "not_run");
  EXPECT_EQ(Find(j, "ATTAIN")["verdict"], "not_run");
  // a required check that did not run is never a pass
  EXPECT_EQ(j["verdict"], "not_run");
}

TEST(VerdictTest, Case2PassesEveryRequirementIncludingAttainability) {
  // GIVEN Case 2 (position system, ideal attitude: no moments, the thrust near hover)
  const sim::Scenario s = sim::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2.toml");
  const auto f = Fly(s, "IAOBS_PAPER");
  const json j = VerdictJson(s, f);
  for (const auto& q : j["requirements"]) EXPECT_EQ(q["verdict"], "pass") << q.dump(2);
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_GT(Find(j, "ATTAIN")["evidence"]["worst_margin_Nm"].get<double>(), 0.0);
}

}  // namespace
}  // namespace tricert::reports
