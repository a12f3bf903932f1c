// Tests of montecarlo/runner.h and run_record.h: the same rows on 1 and 2 threads, a resume
// from a part cut mid-row, the folder rules, the CSV round trip, the rejection counts.

#include "montecarlo/runner.h"

#include <gtest/gtest.h>

#include "montecarlo/statistics.h"
#include "reports/campaign_writer.h"
#include "tests/montecarlo/campaign_files.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::CampaignText;
using tricert::testing::ReadText;
using tricert::testing::WriteText;

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tricert::testing::FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    tricert::testing::WriteShortCase2(dir_, "1.5");
    campaign_ = LoadCampaignFromString(CampaignText("runs = 12\nseed = 11", tricert::testing::kNoiseDispersions), dir_ / "c.toml");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  CampaignRun Run(const std::string& out, int threads, bool resume = false) {
    RunnerOptions o;
    o.out = dir_ / out;
    o.threads = threads;
    o.resume = resume;
    return RunCampaign(campaign_, o);
  }
  std::string Summary(const CampaignRun& r) {
    return reports::CampaignSummaryJson(Summarise(campaign_, r.records)).dump(2);
  }
  std::filesystem::path dir_;
  Campaign campaign_;
};

TEST_F(RunnerTest, SameRowsAndSummaryOnOneAndTwoThreads) {
  // GIVEN one campaign WHEN run on 1 and on 2 threads
  const CampaignRun one = Run("one", 1), two = Run("two", 2);
  // THEN the merged files and the summaries are the same byte for byte
  const std::string a = ReadText(dir_ / "one" / "runs.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 13);
  EXPECT_EQ(a, ReadText(dir_ / "two" / "runs.csv"));
  EXPECT_EQ(Summary(one), Summary(two));
  EXPECT_EQ(one.flown_here, 12u);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "one" / "parts"));  // merged, then removed
}

TEST_F(RunnerTest, ResumesFromAPartCutMidRow) {
  const CampaignRun full = Run("full", 2);
  const std::string merged = ReadText(dir_ / "full" / "runs.csv");
  // GIVEN a killed campaign: its identity, a part with 5 rows and half of a 6th
  std::filesystem::create_directories(dir_ / "cut" / "parts");
  std::filesystem::copy_file(dir_ / "full" / "campaign.json", dir_ / "cut" / "campaign.json");
  std::size_t at = 0;
  for (int k = 0; k < 6; ++k) at = merged.find('\n', at) + 1;
  const std::size_t half = at + (merged.find('\n', at) - at) / 2;
  WriteText(dir_ / "cut" / "parts" / "part-0.csv", merged.substr(0, half));
  // WHEN it is resumed
  const CampaignRun resumed = Run("cut", 1, true);
  // THEN the 5 complete rows were kept, the rest flown, and the result is the uninterrupted one
  EXPECT_EQ(resumed.resumed, 5u);
  EXPECT_EQ(resumed.flown_here, 7u);
  EXPECT_EQ(ReadText(dir_ / "cut" / "runs.csv"), merged);
  EXPECT_EQ(Summary(resumed), Summary(full));
  // AND resuming a finished campaign flies nothing and changes nothing
  const CampaignRun again = Run("cut", 2, true);
  EXPECT_EQ(again.flown_here, 0u);
  EXPECT_EQ(ReadText(dir_ / "cut" / "runs.csv"), merged);
}

TEST_F(RunnerTest, FreshCampaignRefusesAFolderHoldingOne) {
  (void)Run("out", 2);
  EXPECT_THROW((void)Run("out", 2), IoError);
  // AND another campaign refuses to resume it
  const Campaign other = LoadCampaignFromString(CampaignText("runs = 12\nseed = 12", tricert::testing::kNoiseDispersions), dir_ / "c.toml");
  RunnerOptions o;
  o.out = dir_ / "out";
  o.resume = true;
  EXPECT_THROW((void)RunCampaign(other, o), IoError);
}

TEST_F(RunnerTest, CsvRowsReadBackToTheSameRows) {
  std::vector<RunRecord> recs;
  ForEachRun(campaign_, {0, 1, 2}, 2, nullptr, [&](RunRecord&& r) { recs.push_back(std::move(r)); });
  ASSERT_EQ(recs.size(), 3u);
  for (const auto& r : recs) {
    const std::string row = CsvRow(campaign_, r);
    const RunRecord back = ParseCsvRow(campaign_, row, "test");
    EXPECT_EQ(CsvRow(campaign_, back), row);
    EXPECT_EQ(back.verdict, r.verdict);
    EXPECT_EQ(back.channels[0].max_ratio, r.channels[0].max_ratio);  // bit for bit
  }
  EXPECT_THROW((void)ParseCsvRow(campaign_, "3,flown,1", "f.csv:4"), IoError);
}

TEST_F(RunnerTest, SummaryCountsTheRejectedDraws) {
  // GIVEN the initial altitude drawn over +-0.7 m (kb = 0.5 m), 3 draws at most per run
  const Campaign c = LoadCampaignFromString(
      CampaignText("runs = 16\nseed = 4\nmax_draws = 3\nintegration_budget = false",
                   "[[dispersion]]\nfield = \"initial.h_m\"\ndist = \"uniform\"\nlo = 9.3\nhi = 10.7\n"),
      dir_ / "c.toml");
  std::vector<RunRecord> recs;
  ForEachRun(c, [] { std::vector<std::uint64_t> v; for (std::uint64_t i = 0; i < 16; ++i) v.push_back(i); return v; }(), 2,
             nullptr, [&](RunRecord&& r) { recs.push_back(std::move(r)); });
  std::sort(recs.begin(), recs.end(), [](const RunRecord& a, const RunRecord& b) { return a.index < b.index; });
  std::uint64_t expected_draws = 0, expected_runs = 0;
  for (const auto& r : recs) {
    expected_draws += static_cast<std::uint64_t>(r.status == RunStatus::kRejected ? r.attempts : r.attempts - 1);
    expected_runs += r.status == RunStatus::kRejected ? 1 : 0;
  }
  const CampaignSummary s = Summarise(c, recs);
  // THEN every rejected draw is counted, and only the accepted runs are in the probabilities
  EXPECT_GT(expected_draws, 0u);
  EXPECT_EQ(s.rejected_draws, expected_draws);
  EXPECT_EQ(s.rejected_runs, expected_runs);
  EXPECT_EQ(s.flown + s.rejected_runs + s.invalid_runs, 16u);
  EXPECT_EQ(s.any_violation.n, s.flown);
  // AND without the budget the rows say INT-BUDGET did not run
  for (const auto& r : recs) {
    if (r.status == RunStatus::kFlown) {
      EXPECT_EQ(r.budget, verify::Verdict::kNotRun);
    }
  }
}

}  // namespace
}  // namespace tricert::montecarlo
