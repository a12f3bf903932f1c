// Tests of the gain sets the shipped scenarios fly (issue 15): in every scenario IAOBS is the
// tool-tuned set, loaded from its gains file under scenarios/gains/ (whose header is the
// `tricert tune` command that reproduces it), IAOBS_PAPER is the paper's Table 3 "after"
// set and BS its "before" set, both inline.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "controller/gains.h"
#include "model/control_plant.h"
#include "sim/scenario.h"
#include "tests/common/files.h"

namespace tricert::sim {
namespace {

using tricert::testing::kSourceDir;
using tricert::testing::ReadText;

const std::string kScenarios = kSourceDir + "/scenarios/";
const std::string kCascadeFile = "gains/paper_case1_iaobs.toml";
const std::string kPositionFile = "gains/paper_case1_iaobs_position.toml";
const std::string kFullFile = "gains/paper_case1_full_hover_iaobs.toml";

struct Shipped {
  const char* scenario;
  std::string gains_file;  ///< relative to scenarios/
};

const std::vector<Shipped> kShipped = {
    {"paper_case1", kCascadeFile},          {"hover_certify", kCascadeFile},
    {"paper_case2", kPositionFile},         {"paper_case2_variance", kPositionFile},
    {"paper_case1_full", kFullFile},        {"paper_case1_full_hover", kFullFile},
    {"transition", kFullFile},              {"back_transition", kFullFile},
};

// Table 3 of the paper: "after" (IAO) in the attitude channels, doc 01 s6's slower position
// row; "before" (BS).
constexpr controller::ChannelGains kPaperAttitude{7.4261, 4.2764, 1.3285, 0.2265};
constexpr controller::ChannelGains kPaperPosition{1.0, 2.0, 10.0, 0.2};
constexpr controller::ChannelGains kBsAttitude{10.0, 5.0, 1.0, 0.5};
constexpr controller::ChannelGains kBsPosition{1.0, 2.0, 1.0, 0.5};

bool SameBits(const controller::ChannelGains& a, const controller::ChannelGains& b) {
  return std::memcmp(&a.c_a, &b.c_a, sizeof(double)) == 0 && std::memcmp(&a.c_b, &b.c_b, sizeof(double)) == 0 &&
         std::memcmp(&a.l, &b.l, sizeof(double)) == 0 && std::memcmp(&a.tau_s, &b.tau_s, sizeof(double)) == 0;
}

bool Equal(const controller::ChannelGains& a, const controller::ChannelGains& b) {
  return a.c_a == b.c_a && a.c_b == b.c_b && a.l == b.l && a.tau_s == b.tau_s;
}

/// The IAOBS set of a gains file as a scenario of `plant` loads it (the file's own scenario).
const GainSet& TunedOf(const Scenario& s) { return s.Gains("IAOBS"); }

class ShippedGainsTest : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedGainsTest, IaobsIsTheToolTunedSetAndIaobsPaperIsTable3) {
  const Shipped& p = GetParam();
  // GIVEN the shipped scenario
  const Scenario s = LoadScenario(kScenarios + p.scenario + ".toml");
  // THEN it flies IAOBS by default, loaded from its gains file ...
  EXPECT_EQ(s.default_gains, "IAOBS");
  EXPECT_EQ(s.gain_files, (std::vector<std::string>{p.gains_file}));
  const GainSet& tuned = s.Gains("IAOBS");
  EXPECT_EQ(tuned.where.rfind(kScenarios + p.gains_file + ":", 0), 0u) << tuned.where;
  // ... whose header is the command that reproduces it
  const std::string header = ReadText(kScenarios + p.gains_file);
  const std::string tuned_on = p.gains_file == kFullFile ? "paper_case1_full_hover" : "paper_case1";
  EXPECT_NE(header.find("# Reproduce: tricert tune scenarios/" + tuned_on +
                        ".toml --channel all --budget 3000 --seed 1 --algorithm IAO --name IAOBS --threads 2"),
            std::string::npos)
      << header.substr(0, 600);
  // AND IAOBS_PAPER and BS are inline, the paper's Table 3 "after" and "before"
  const GainSet& paper = s.Gains("IAOBS_PAPER");
  const GainSet& bs = s.Gains("BS");
  EXPECT_EQ(paper.where.rfind(kScenarios + p.scenario + ".toml:", 0), 0u) << paper.where;
  for (int i = 0; i < s.NumChannels(); ++i) {
    SCOPED_TRACE(model::ChannelName(i));
    const bool attitude = i >= model::kRoll;
    EXPECT_TRUE(Equal(paper.channel[i], attitude ? kPaperAttitude : kPaperPosition));
    EXPECT_TRUE(Equal(bs.channel[i], attitude ? kBsAttitude : kBsPosition));
    // AND the tuned set is not the paper's in any channel and keeps the paper's rho > 0
    EXPECT_FALSE(Equal(tuned.channel[i], paper.channel[i]));
    EXPECT_GT(controller::AnalyzeGains(tuned.channel[i]).rho, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryScenario, ShippedGainsTest, ::testing::ValuesIn(kShipped),
                         [](const ::testing::TestParamInfo<Shipped>& info) { return std::string(info.param.scenario); });

TEST(ShippedGainsFilesTest, EveryScenarioOfAPlantFliesTheSameTunedSetBitForBit) {
  // GIVEN the scenarios that tuned the sets (paper_case1 for the cascade and the position-only
  // plant, paper_case1_full_hover for the full vehicle)
  const Scenario case1 = LoadScenario(kScenarios + "paper_case1.toml");
  const Scenario full = LoadScenario(kScenarios + "paper_case1_full_hover.toml");
  for (const Shipped& p : kShipped) {
    SCOPED_TRACE(p.scenario);
    const Scenario s = LoadScenario(kScenarios + p.scenario + ".toml");
    const Scenario& source = p.gains_file == kFullFile ? full : case1;
    // THEN each scenario's IAOBS is that set, bit for bit, in every channel it flies: the
    // position-only file is the altitude, x and y rows of the cascade's
    for (int i = 0; i < s.NumChannels(); ++i) {
      EXPECT_TRUE(SameBits(TunedOf(s).channel[i], TunedOf(source).channel[i])) << model::ChannelName(i);
    }
  }
  // AND the two tunings differ (the full vehicle's objective also scores attainability and
  // the invariant-set certificate)
  EXPECT_FALSE(Equal(TunedOf(case1).channel[model::kRoll], TunedOf(full).channel[model::kRoll]));
  // AND the position-only file says where its rows come from, with the same command
  const std::string position = ReadText(kScenarios + kPositionFile);
  const std::string cascade = ReadText(kScenarios + kCascadeFile);
  const auto line = [](const std::string& text) {
    const auto at = text.find("# Reproduce: ");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
  };
  EXPECT_FALSE(line(cascade).empty());
  EXPECT_EQ(line(position), line(cascade));
}

}  // namespace
}  // namespace tricert::sim
