// End-to-end tests of `tricert montecarlo`, `replay` and `falsify` through the built binary
// (TRICERT_BINARY): a campaign killed with SIGKILL once some rows exist, resumed, equals an
// uninterrupted one byte for byte; a replayed run re-flies its row; falsify writes a point
// that replay flies.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/montecarlo/campaign_files.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::ReadText;

const std::string kBinary = TRICERT_BINARY;

int Tricert(const std::string& args) {
  const int rc = std::system((kBinary + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class CampaignCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tricert::testing::FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    tricert::testing::WriteShortCase2(dir_, "3.0");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Campaign(int runs) {
    const auto p = dir_ / "c.toml";
    tricert::testing::WriteText(p, tricert::testing::CampaignText("runs = " + std::to_string(runs) + "\nseed = 9",
                                                                  tricert::testing::kNoiseDispersions));
    return p.string();
  }
  std::filesystem::path dir_;
};

long Lines(const std::filesystem::path& p) {
  const std::string s = ReadText(p);
  return std::count(s.begin(), s.end(), '\n');
}

TEST_F(CampaignCliTest, KilledCampaignResumesToTheUninterruptedResult) {
  const std::string c = Campaign(120);
  // GIVEN the campaign flown without interruption
  ASSERT_EQ(Tricert("montecarlo " + c + " --out " + (dir_ / "full").string() + " --threads 2"), 0);
  // WHEN it is flown again, killed (SIGKILL) once some rows are written, and resumed
  const std::string out = (dir_ / "cut").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    ::execl(kBinary.c_str(), kBinary.c_str(), "montecarlo", c.c_str(), "--out", out.c_str(), "--threads", "1", nullptr);
    std::_Exit(127);
  }
  const auto part = dir_ / "cut" / "parts" / "part-0.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Lines(part) < 6 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign ended before the kill";
  const long kept = Lines(part) - 1;
  EXPECT_GE(kept, 5);
  EXPECT_LT(kept, 120);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "cut" / "runs.csv"));
  // (a fresh start in the killed folder is refused: it holds a campaign)
  EXPECT_EQ(Tricert("montecarlo " + c + " --out " + out), 2);
  ASSERT_EQ(Tricert("montecarlo " + c + " --out " + out + " --resume --threads 2"), 0);
  // THEN the merged rows and the summary equal the uninterrupted run's byte for byte
  EXPECT_EQ(ReadText(dir_ / "cut" / "runs.csv"), ReadText(dir_ / "full" / "runs.csv"));
  EXPECT_EQ(ReadText(dir_ / "cut" / "summary.json"), ReadText(dir_ / "full" / "summary.json"));
  EXPECT_EQ(Lines(dir_ / "cut" / "runs.csv"), 121);
}

TEST_F(CampaignCliTest, ReplayReFliesTheRunOfTheRow) {
  const std::string c = Campaign(4);
  ASSERT_EQ(Tricert("montecarlo " + c + " --out " + (dir_ / "mc").string()), 0);
  const auto summary = nlohmann::json::parse(ReadText(dir_ / "mc" / "summary.json"));
  const auto worst = summary["worst_runs"][0]["run"].get<std::uint64_t>();
  // WHEN the worst run is replayed
  const int rc = Tricert("replay " + c + " --run " + std::to_string(worst) + " --out " + (dir_ / "replay").string());
  EXPECT_TRUE(rc == 0 || rc == 1 || rc == 3) << rc;
  // THEN its full trajectory is written and its barrier use is the row's
  const auto result = nlohmann::json::parse(ReadText(dir_ / "replay" / "result.json"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "replay" / "trajectory.csv"));
  const double margin = summary["worst_runs"][0]["margin"].get<double>();
  double m = 1;
  for (const auto& ch : result["channels"]) m = std::min(m, 1 - ch["max_barrier_ratio"].get<double>());
  EXPECT_EQ(m, margin);
  EXPECT_EQ(Tricert("replay " + c + " --run 4 --out " + (dir_ / "r2").string()), 2);  // outside [0, runs)
}

TEST_F(CampaignCliTest, FalsifyWritesAReplayableWorstPoint) {
  const std::string c = Campaign(4);
  const std::string out = (dir_ / "fz").string();
  ASSERT_EQ(Tricert("falsify " + c + " --budget 14 --out " + out), 0);
  const auto f = nlohmann::json::parse(ReadText(dir_ / "fz" / "falsify.json"));
  EXPECT_EQ(f["history"].size(), 14u);  // population 7 (4 + 3 ln 3), 1 generation
  const double worst = f["worst"]["margin"].get<double>();
  for (const auto& h : f["history"]) EXPECT_GE(h[0].get<double>(), worst);
  // AND the same seed gives the same search
  ASSERT_EQ(Tricert("falsify " + c + " --budget 14 --out " + (dir_ / "fz2").string()), 0);
  EXPECT_EQ(ReadText(dir_ / "fz2" / "falsify.json"), ReadText(dir_ / "fz" / "falsify.json"));
  // AND the point replays to the margin found
  const std::string point = (dir_ / "fz" / "worst_point.toml").string();
  const int rc = Tricert("replay " + point + " --run 0 --out " + (dir_ / "rp").string());
  EXPECT_TRUE(rc == 0 || rc == 1 || rc == 3) << rc;
  const auto result = nlohmann::json::parse(ReadText(dir_ / "rp" / "result.json"));
  double m = 1;
  for (const auto& ch : result["channels"]) m = std::min(m, 1 - ch["max_barrier_ratio"].get<double>());
  EXPECT_EQ(m, worst);
}

}  // namespace
}  // namespace tricert::montecarlo
