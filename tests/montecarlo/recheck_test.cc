// Tests of montecarlo/recheck.h: the recheck picks the recheck_worst smallest margins and
// every barrier failure (a planted campaign whose margin is monotone in a drawn value), it is
// the same on 1 and 2 threads and after a resume, and a planted disagreement (a budget that
// cannot be met) is reported as not budgeted with the runs named.

#include "montecarlo/recheck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "montecarlo/runner.h"
#include "montecarlo/statistics.h"
#include "reports/campaign_writer.h"
#include "tests/montecarlo/campaign_files.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::CampaignText;
using tricert::testing::ReadText;
using tricert::testing::WriteText;

/// The initial altitude error drawn in [0.15, 0.45] m (kb = 0.5 m) sets the margin: the
/// larger the drawn initial.h_m, the smaller the margin. Every 4th run (index 3 mod 4) meets a
/// d4 amplitude of 40 m/s^2 and crosses the altitude barrier.
const std::string kPlanted = R"(
[[dispersion]]
field = "initial.h_m"
dist = "uniform"
lo = 10.15
hi = 10.45

[[dispersion]]
field = "disturbance.altitude[0].cos"
dist = "list"
values = [0.5, 0.5, 0.5, 40.0]
pick = "cycle"
)";

const std::string kChecksOff = "integration_budget = false\nattainability = false\n";

class RecheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tricert::testing::FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    tricert::testing::WriteShortCase2(dir_, "1.5");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  Campaign Load(const std::string& head, const std::string& dispersions) {
    return LoadCampaignFromString(CampaignText(head, dispersions), dir_ / "c.toml");
  }
  CampaignRun Run(const Campaign& c, const std::string& out, int threads, bool resume = false) {
    RunnerOptions o;
    o.out = dir_ / out;
    o.threads = threads;
    o.resume = resume;
    return RunCampaign(c, o);
  }
  static std::string Json(const RecheckReport& r) { return reports::RecheckJson(r).dump(2); }
  static std::vector<std::uint64_t> Indices(const std::vector<RecheckPick>& p) {
    std::vector<std::uint64_t> v;
    for (const auto& x : p) v.push_back(x.index);
    return v;
  }
  std::filesystem::path dir_;
};

/// A flown row with the given max |e1|/kb per channel and barrier verdict.
RunRecord Row(std::uint64_t index, std::vector<double> ratios, verify::Verdict barrier = verify::Verdict::kPass) {
  RunRecord r;
  r.index = index;
  r.barrier = barrier;
  for (double x : ratios) {
    ChannelRecord ch;
    ch.max_ratio = x;
    ch.blf = x >= 1 ? verify::Verdict::kFail : verify::Verdict::kPass;
    r.channels.push_back(ch);
  }
  return r;
}

TEST_F(RecheckTest, SelectionIsTheSmallestMarginsThenEveryFailureTiesByIndexCapped) {
  Campaign c = Load("runs = 300\nseed = 1\n" + kChecksOff + "recheck_worst = 3", "");
  // GIVEN rows whose margins are known: run 4 the smallest (0.1), runs 2 and 6 tied (0.3),
  // run 7 a barrier failure ranked far down (its row says fail), a rejected run 8
  std::vector<RunRecord> rows = {Row(0, {0.5, 0.2, 0.1}), Row(1, {0.6, 0.1, 0.1}), Row(2, {0.7, 0.2, 0.3}),
                                 Row(3, {0.2, 0.2, 0.2}), Row(4, {0.9, 0.1, 0.1}), Row(5, {0.1, 0.5, 0.1}),
                                 Row(6, {0.1, 0.7, 0.1}), Row(7, {0.1, 0.1, 0.1}, verify::Verdict::kFail)};
  RunRecord rejected;
  rejected.index = 8;
  rejected.status = RunStatus::kRejected;
  rows.push_back(rejected);
  // WHEN the recheck selects
  const std::vector<RecheckPick> p = SelectRecheck(c, rows);
  // THEN the 3 smallest margins (ties by index), then the failure, worst first
  EXPECT_EQ(Indices(p), (std::vector<std::uint64_t>{4, 2, 6, 7}));
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].margin, 1.0 - 0.9);
  EXPECT_TRUE(p[0].smallest && !p[0].barrier_failed);
  EXPECT_TRUE(!p[3].smallest && p[3].barrier_failed);
  EXPECT_EQ(p[3].rank, 7u);
  // AND a NaN ratio (a diverged flight) is never ranked safe: it is picked first
  rows[3].channels[1].max_ratio = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(rows[3].Margin()));
  EXPECT_EQ(Indices(SelectRecheck(c, rows)), (std::vector<std::uint64_t>{3, 4, 2, 7}));
  // AND recheck_worst = 0 selects nothing, nor does a campaign whose rows had every check
  c.recheck_worst = 0;
  EXPECT_TRUE(SelectRecheck(c, rows).empty());
  c.recheck_worst = 3;
  c.integration_budget = c.attainability = true;
  EXPECT_TRUE(SelectRecheck(c, rows).empty());
  c.attainability = false;  // one check off is enough
  EXPECT_EQ(SelectRecheck(c, rows).size(), 4u);
  // AND at most kRecheckMax runs, worst first, however many fail
  c.recheck_worst = kRecheckMax;
  std::vector<RunRecord> many;
  for (std::uint64_t i = 0; i < 300; ++i) many.push_back(Row(i, {1.0 + 1e-3 * static_cast<double>(i)}, verify::Verdict::kFail));
  const auto capped = SelectRecheck(c, many);
  ASSERT_EQ(capped.size(), static_cast<std::size_t>(kRecheckMax));
  EXPECT_EQ(capped.front().index, 299u);
  EXPECT_EQ(capped.back().index, 100u);
}

TEST_F(RecheckTest, PlantedCampaignRechecksTheLargestInitialErrorsAndTheFailuresWithEveryCheck) {
  // GIVEN the planted campaign flown without the budget and the attainability check
  const Campaign c = Load("runs = 12\nseed = 5\n" + kChecksOff + "recheck_worst = 5", kPlanted);
  const CampaignRun run = Run(c, "out", 2);
  // (the plant works: runs 3, 7, 11 fail their barrier, the others do not)
  std::vector<std::uint64_t> failing, others;
  for (const auto& r : run.records) (r.barrier == verify::Verdict::kFail ? failing : others).push_back(r.index);
  ASSERT_EQ(failing, (std::vector<std::uint64_t>{3, 7, 11}));
  // the passing runs, largest drawn initial altitude first: the smallest margins
  std::sort(others.begin(), others.end(), [&run](std::uint64_t a, std::uint64_t b) {
    return std::stod(run.records[a].values[0]) > std::stod(run.records[b].values[0]);
  });
  // WHEN the recheck runs
  const RecheckReport rep = Recheck(c, run.records, 2);
  // THEN it re-flew the 3 failures (the smallest margins) and the 2 largest initial errors,
  // worst first, and each with every check
  ASSERT_EQ(rep.runs.size(), 5u);
  std::vector<std::uint64_t> got;
  for (const auto& x : rep.runs) got.push_back(x.pick.index);
  EXPECT_EQ(std::vector<std::uint64_t>(got.begin() + 3, got.end()), (std::vector<std::uint64_t>{others[0], others[1]}));
  std::vector<std::uint64_t> first3(got.begin(), got.begin() + 3);
  std::sort(first3.begin(), first3.end());
  EXPECT_EQ(first3, failing);
  for (const auto& x : rep.runs) {
    EXPECT_NE(x.budget, verify::Verdict::kNotRun) << x.pick.index;
    EXPECT_NE(x.attain, verify::Verdict::kNotRun) << x.pick.index;
    EXPECT_FALSE(x.budget_summary.empty());
    EXPECT_TRUE(x.same_flight) << "run " << x.pick.index << " did not re-fly its row";
  }
  EXPECT_EQ(rep.barrier_failures, 3u);
  EXPECT_EQ(rep.failures_left_out, 0u);
  // AND the passing re-checked runs met their budget and kept their verdicts
  for (std::size_t k = 3; k < rep.runs.size(); ++k) {
    EXPECT_TRUE(rep.runs[k].agrees) << rep.runs[k].pick.index << ": " << rep.runs[k].disagreement;
    EXPECT_EQ(rep.runs[k].budget, verify::Verdict::kPass);
  }
  ASSERT_TRUE(rep.smallest_margin_not_rechecked.has_value());
  EXPECT_GE(*rep.smallest_margin_not_rechecked, rep.runs.back().pick.margin);
  // AND summary.json carries the block, the console says it in one line
  CampaignSummary s = Summarise(c, run.records);
  s.recheck = rep;
  const auto j = reports::CampaignSummaryJson(s);
  ASSERT_TRUE(j.contains("recheck"));
  EXPECT_EQ(j["recheck"]["status"], RecheckStatusName(rep.status));
  EXPECT_EQ(j["recheck"]["runs"].size(), 5u);
  EXPECT_NE(SummaryText(s).find("  recheck: " + rep.statement + "\n"), std::string::npos);
}

TEST_F(RecheckTest, SameReportOnOneAndTwoThreadsAndAfterAResume) {
  const Campaign c = Load("runs = 12\nseed = 7\n" + kChecksOff + "recheck_worst = 3", kPlanted);
  // GIVEN the campaign flown on 1 thread and on 2, and one killed after 5 rows and resumed
  const CampaignRun one = Run(c, "one", 1), two = Run(c, "two", 2);
  const std::string merged = ReadText(dir_ / "one" / "runs.csv");
  std::filesystem::create_directories(dir_ / "cut" / "parts");
  std::filesystem::copy_file(dir_ / "one" / "campaign.json", dir_ / "cut" / "campaign.json");
  std::size_t at = 0;
  for (int k = 0; k < 6; ++k) at = merged.find('\n', at) + 1;
  WriteText(dir_ / "cut" / "parts" / "part-0.csv", merged.substr(0, at));
  const CampaignRun resumed = Run(c, "cut", 2, true);
  ASSERT_EQ(resumed.resumed, 5u);
  // WHEN each is re-checked (on 1 and on 2 threads)
  const std::string a = Json(Recheck(c, one.records, 1));
  // THEN the reports are the same byte for byte
  EXPECT_EQ(Json(Recheck(c, two.records, 2)), a);
  EXPECT_EQ(Json(Recheck(c, resumed.records, 2)), a);
  EXPECT_NE(a.find("\"runs\""), std::string::npos);
}

TEST_F(RecheckTest, BudgetThatCannotBeMetIsNotBudgetedWithTheRunsNamed) {
  // GIVEN runs starting at 0.499 kb of the altitude barrier (margin 0.002: 1 mm), whose odd
  // indices ask for a budget factor of 1e12: their reruns would have to agree to 1e-15 m
  WriteText(dir_ / "base.toml", tricert::testing::Replaced(ReadText(dir_ / "base.toml"), {{"h_m = 10.0", "h_m = 10.499"}}));
  const Campaign c = Load("runs = 6\nseed = 3\n" + kChecksOff + "recheck_worst = 6",
                          "[[dispersion]]\nfield = \"integration.budget_factor\"\ndist = \"list\"\nvalues = [10.0, 1e12]\npick = \"cycle\"\n");
  const CampaignRun run = Run(c, "out", 2);
  // WHEN every run is re-checked
  const RecheckReport rep = Recheck(c, run.records, 2);
  // THEN the odd runs' INT-BUDGET is inconclusive, their BLF passes become inconclusive, and
  // the campaign's barrier verdicts are not budgeted, the runs named
  EXPECT_EQ(rep.status, RecheckStatus::kNotBudgeted) << Json(rep);
  EXPECT_EQ(rep.disagreeing, (std::vector<std::uint64_t>{1, 3, 5}));
  EXPECT_NE(rep.statement.find("runs 1, 3, 5 disagree"), std::string::npos) << rep.statement;
  for (const auto& x : rep.runs) {
    if (x.pick.index % 2 == 1) {
      EXPECT_EQ(x.budget, verify::Verdict::kInconclusive);
      EXPECT_EQ(x.row_barrier, verify::Verdict::kPass);
      EXPECT_EQ(x.barrier, verify::Verdict::kInconclusive);
      EXPECT_NE(x.disagreement.find("INT-BUDGET inconclusive"), std::string::npos) << x.disagreement;
      EXPECT_NE(x.disagreement.find("BLF-altitude pass in the row, inconclusive with every check"), std::string::npos) << x.disagreement;
    } else {
      EXPECT_TRUE(x.agrees) << x.pick.index << ": " << x.disagreement;
    }
  }
  EXPECT_FALSE(rep.smallest_margin_not_rechecked.has_value());  // every run was re-checked
}

TEST_F(RecheckTest, NotNeededWithEveryCheckAndOffAtZero) {
  // GIVEN rows that had every check WHEN re-checked THEN nothing is flown: not needed
  const Campaign all = Load("runs = 2\nseed = 3", tricert::testing::kNoiseDispersions);
  std::vector<RunRecord> rows = {Row(0, {0.5, 0.5, 0.5}), Row(1, {0.9, 0.5, 0.5})};
  const RecheckReport a = Recheck(all, rows, 1);
  EXPECT_EQ(a.status, RecheckStatus::kNotNeeded);
  EXPECT_TRUE(a.runs.empty());
  // AND with a check off and recheck_worst = 0: off, and the statement says unbudgeted
  const Campaign off = Load("runs = 2\nseed = 3\nintegration_budget = false\nrecheck_worst = 0", tricert::testing::kNoiseDispersions);
  const RecheckReport b = Recheck(off, rows, 1);
  EXPECT_EQ(b.status, RecheckStatus::kOff);
  EXPECT_TRUE(b.runs.empty());
  EXPECT_NE(b.statement.find("not budgeted"), std::string::npos) << b.statement;
}

}  // namespace
}  // namespace tricert::montecarlo
