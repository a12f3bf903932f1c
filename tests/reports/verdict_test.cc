// Tests of reports/verdict.h: the verdict document's requirements, their verdicts and the
// combination rule, on real flights.

#include "reports/verdict.h"

#include "verify/flight_attainability.h"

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

verify::CheckedFlight Fly(const verify::Scenario& s, const std::string& gains) {
  verify::RunOptions o;
  o.gains = gains;
  o.mode = verify::Mode::kSampled;
  return verify::SimulateChecked(s, o);
}

TEST(VerdictTest, IaobsCase1PassesEveryRequirementButAttainabilityWithEvidence) {
  const verify::Scenario s = verify::LoadScenario(kCase1);
  const auto f = Fly(s, "IAOBS");
  const auto att = verify::CheckFlightAttainability(s, f.result);
  const json j = VerdictJson(s, f.result, FlightEvidence{&f.budget, &att});
  EXPECT_EQ(j["schema"], kVerdictSchema);
  std::set<std::string> ids;
  for (const auto& q : j["requirements"]) {
    ids.insert(q["id"].get<std::string>());
    EXPECT_TRUE(q.contains("requires") && q.contains("source") && q.contains("evidence")) << q["id"];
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
  const verify::Scenario s = verify::LoadScenario(kCase1);
  const auto f = Fly(s, "BS");
  const json j = VerdictJson(s, f.result, FlightEvidence{&f.budget, nullptr});
  // THEN every GAIN fails on l = 1 (rho = 0), while the barriers pass: the document fails
  for (const char* ch : {"altitude", "roll", "yaw"}) {
    EXPECT_EQ(Find(j, std::string("GAIN-") + ch)["verdict"], "fail");
    EXPECT_EQ(Find(j, std::string("GAIN-") + ch)["evidence"]["rho"].get<double>(), 0.0);
    EXPECT_EQ(Find(j, std::string("BLF-") + ch)["verdict"], "pass");
  }
  EXPECT_EQ(j["verdict"], "fail");
}

TEST(VerdictTest, PidHasNoLyapunovOrGainRequirementsAndAMissingBudgetIsInconclusive) {
  const verify::Scenario s = verify::LoadScenario(kCase1);
  verify::RunOptions o;
  o.gains = "PID";
  const auto r = verify::Simulate(s, o);
  const json j = VerdictJson(s, r, FlightEvidence{});
  for (const auto& q : j["requirements"]) {
    const std::string id = q["id"];
    EXPECT_TRUE(id.rfind("LYAP-", 0) != 0 && id.rfind("GAIN-", 0) != 0) << id;
  }
  EXPECT_EQ(Find(j, "INT-BUDGET")["verdict"], "inconclusive");
  EXPECT_EQ(Find(j, "ATTAIN")["verdict"], "inconclusive");
  EXPECT_NE(j["verdict"], "pass");
}

TEST(VerdictTest, Case2PassesEveryRequirementIncludingAttainability) {
  // GIVEN Case 2 (position system, ideal attitude: no moments, the thrust near hover)
  const verify::Scenario s = verify::LoadScenario(std::string(TRICERT_SOURCE_DIR) + "/scenarios/paper_case2.toml");
  const auto f = Fly(s, "IAOBS");
  const auto att = verify::CheckFlightAttainability(s, f.result);
  const json j = VerdictJson(s, f.result, FlightEvidence{&f.budget, &att});
  for (const auto& q : j["requirements"]) EXPECT_EQ(q["verdict"], "pass") << q.dump(2);
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_GT(Find(j, "ATTAIN")["evidence"]["worst_margin_Nm"].get<double>(), 0.0);
}

TEST(VerdictTest, CombineTakesTheWorst) {
  auto doc = [](std::initializer_list<const char*> vs) {
    json a = json::array();
    for (const char* v : vs) a.push_back({{"verdict", v}});
    return a;
  };
  EXPECT_EQ(CombineVerdicts(doc({"pass", "pass"})), "pass");
  EXPECT_EQ(CombineVerdicts(doc({"pass", "inconclusive"})), "inconclusive");
  EXPECT_EQ(CombineVerdicts(doc({"inconclusive", "fail", "pass"})), "fail");
  EXPECT_EQ(CombineVerdicts(json::array()), "pass");
}

}  // namespace
}  // namespace tricert::reports
