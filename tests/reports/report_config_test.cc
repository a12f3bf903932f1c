// The report file's reader (reports/report_config.h): located errors for unknown and
// inapplicable fields, names that would be paths, the shipped default.

#include "reports/report_config.h"

#include <gtest/gtest.h>

#include <string>

#include "common/errors.h"

namespace {

using tricert::ConfigError;
using tricert::reports::LoadReportConfig;
using tricert::reports::LoadReportConfigFromString;
using tricert::reports::StageKind;

const std::string kSource = TRICERT_SOURCE_DIR;
const std::string kFile = kSource + "/scenarios/r.toml";  // relative paths resolve in scenarios/

std::string ErrorOf(const std::string& text) {
  try {
    LoadReportConfigFromString(text, kFile);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReportConfigTest, TheShippedDefaultLoadsWithEveryStageKind) {
  const auto c = LoadReportConfig(kSource + "/scenarios/default_report.toml");
  EXPECT_EQ(c.name, "default_report");
  bool kinds[8] = {};
  for (const auto& s : c.stages) kinds[static_cast<int>(s.kind)] = true;
  for (bool k : kinds) EXPECT_TRUE(k);
  EXPECT_EQ(c.hash.rfind("fnv1a64:", 0), 0u);
}

TEST(ReportConfigTest, TheShippedDefaultFliesThePapersSetBesideTheToolTunedOneAsABaseline) {
  // GIVEN the main job WHEN loaded THEN every flight, gains and prove stage of the candidate
  // (IAOBS, the tool-tuned set) has a twin on the same scenario with the paper's IAOBS_PAPER,
  // reported but not deciding, and the candidate's stages decide
  const auto c = LoadReportConfig(kSource + "/scenarios/default_report.toml");
  int twins = 0;
  for (const auto& s : c.stages) {
    if (s.kind != StageKind::kFlight && s.kind != StageKind::kGains && s.kind != StageKind::kProve) continue;
    if (s.gains != "IAOBS") continue;
    EXPECT_TRUE(s.required) << s.id;
    bool twin = false;
    for (const auto& p : c.stages) {
      twin = twin || (p.kind == s.kind && p.scenario == s.scenario && p.gains == "IAOBS_PAPER" && !p.required &&
                      p.channel == s.channel);
    }
    EXPECT_TRUE(twin) << s.id;
    ++twins;
  }
  EXPECT_EQ(twins, 6);  // case1_full, case2, transition, back_transition, gains_iaobs, prove_roll
  // AND the comparisons keep IAOBS as the candidate (the scenarios' own IAOBS_PAPER, BS and
  // PID fly beside it)
  for (const auto& s : c.stages) {
    if (s.kind == StageKind::kCompare) EXPECT_EQ(s.candidate, "IAOBS") << s.id;
  }
}

TEST(ReportConfigTest, AFlightStageMayBeABaselineThatDoesNotDecide) {
  const auto c = LoadReportConfigFromString(
      "name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"flight\"\nscenario = \"paper_case2.toml\"\nrequired = false\n", kFile);
  ASSERT_EQ(c.stages.size(), 1u);
  EXPECT_FALSE(c.stages[0].required);
}

TEST(ReportConfigTest, AnUnknownFieldIsAnErrorWithLineAndColumn) {
  const std::string e = ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"gains\"\nscenario = \"paper_case1.toml\"\ngainz = \"BS\"\n");
  EXPECT_NE(e.find("r.toml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("gainz"), std::string::npos) << e;
}

TEST(ReportConfigTest, AFieldOfAnotherKindIsAnErrorNotIgnored) {
  const std::string e = ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"gains\"\nscenario = \"paper_case1.toml\"\nmode = \"sampled\"\n");
  EXPECT_NE(e.find("r.toml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("stage[0].mode"), std::string::npos) << e;
  EXPECT_NE(e.find("no such field on a 'gains' stage"), std::string::npos) << e;
}

TEST(ReportConfigTest, StageIdsAreNamesNotPaths) {
  for (const char* id : {"../x", "/tmp/x", ".", ""}) {
    const std::string e = ErrorOf(std::string("name = \"r\"\n[[stage]]\nid = \"") + id +
                                  "\"\nkind = \"gains\"\nscenario = \"paper_case1.toml\"\n");
    EXPECT_NE(e.find("r.toml:3:"), std::string::npos) << id << ": " << e;
  }
  const std::string dup = ErrorOf(
      "name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"gains\"\nscenario = \"paper_case1.toml\"\n[[stage]]\nid = \"a\"\n"
      "kind = \"gains\"\nscenario = \"paper_case1.toml\"\n");
  EXPECT_NE(dup.find("distinct stage ids"), std::string::npos) << dup;
}

TEST(ReportConfigTest, BadValuesNameTheFieldAndWhatWasExpected) {
  EXPECT_NE(ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"fly\"\n").find("stage[0].kind = \"fly\": expected one of compare"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"flight\"\nscenario = \"nope.toml\"\n").find("a readable file"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"montecarlo\"\ncampaign = \"paper_case2_campaign.toml\"\nthreads = 65\n")
                .find("threads"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name = \"r\"\n").find("at least one [[stage]]"), std::string::npos);
  EXPECT_NE(ErrorOf("name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"compare\"\nscenario = \"paper_case1.toml\"\npaper_figures = \"case2\"\n")
                .find("on a compare stage"),
            std::string::npos);
}

}  // namespace
