// End-to-end tests of `tricert optbench` (the built binary, TRICERT_BINARY): --quick writes
// its files, the same results whatever --threads, and bad flags exit 2 naming the flag.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/common/files.h"

namespace {

namespace fs = std::filesystem;
using tricert::testing::ReadText;

fs::path FreshDir(const std::string& tag) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("tricert_optbench_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Runs `tricert <args...>`; its stdout and stderr land in `log`.
int Tricert(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = std::string("'") + TRICERT_BINARY + "'";
  for (const auto& a : args) cmd.append(" '").append(a).append("'");
  cmd.append(" > '").append(log.string()).append("' 2>&1");
  const int status = std::system(cmd.c_str());
  return (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
}

TEST(OptbenchCli, QuickWritesItsFilesAndTheSameResultsWhateverTheThreads) {
  const fs::path dir = FreshDir("quick");
  ASSERT_EQ(Tricert({"optbench", "--quick", "--threads", "1", "--out", (dir / "a").string()}, dir / "a.log"), 0)
      << ReadText(dir / "a.log");
  ASSERT_EQ(Tricert({"optbench", "--quick", "--threads", "2", "--out", (dir / "b").string()}, dir / "b.log"), 0)
      << ReadText(dir / "b.log");
  for (const char* f : {"optbench.json", "summary.csv", "ranks.md", "convergence.csv", "convergence_sphere_d10.svg",
                        "convergence_rastrigin_d10.svg", "convergence_cec14_f1_d10.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
  }
  auto a = nlohmann::json::parse(ReadText(dir / "a" / "optbench.json"));
  auto b = nlohmann::json::parse(ReadText(dir / "b" / "optbench.json"));
  EXPECT_EQ(a["schema"], "tricert.optbench/1");
  EXPECT_EQ(a["settings"]["seeds"], 5);
  EXPECT_EQ(a["settings"]["budgets"]["10"], 1000);
  ASSERT_EQ(a["statistics"].size(), 27u);  // 3 functions x 1 dim x 9 algorithms
  EXPECT_EQ(a["statistics"][0]["errors"].size(), 5u);
  EXPECT_EQ(a["iao_vs_ao"].size(), 3u);
  // Everything but the wall times is the same with 1 and 2 threads
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a, b);
  EXPECT_EQ(ReadText(dir / "a" / "summary.csv"), ReadText(dir / "b" / "summary.csv"));
  EXPECT_EQ(ReadText(dir / "a" / "ranks.md"), ReadText(dir / "b" / "ranks.md"));
  EXPECT_EQ(ReadText(dir / "a" / "convergence.csv"), ReadText(dir / "b" / "convergence.csv"));
  const std::string md = ReadText(dir / "a" / "ranks.md");
  EXPECT_NE(md.find("| function | IAO | AO | random | DE | SADE | PSO | CMA-ES | ABC | GWO |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mean rank |"), std::string::npos);
  EXPECT_NE(md.find("## IAO against AO"), std::string::npos);
  EXPECT_NE(ReadText(dir / "a.log").find("| cec14_f1 |"), std::string::npos);  // ranks.md is printed
  EXPECT_NE(ReadText(dir / "a" / "convergence_sphere_d10.svg").find("<svg"), std::string::npos);
  const std::string csv = ReadText(dir / "a" / "convergence.csv");
  EXPECT_EQ(csv.rfind("function,dim,algorithm,evaluations,median_error,q1_error,q3_error\n", 0), 0u);
  EXPECT_NE(csv.find("sphere,10,IAO,1000,"), std::string::npos);  // the curve ends at the budget
}

TEST(OptbenchCli, ASubsetOfFunctionsAlgorithmsAndDims) {
  const fs::path dir = FreshDir("subset");
  ASSERT_EQ(Tricert({"optbench", "--functions", "levy,cec14_f8", "--algorithms", "IAO,DE", "--dims", "2", "--seeds", "3",
                     "--budget-per-dim", "50", "--out", (dir / "o").string()},
                    dir / "log"),
            0)
      << ReadText(dir / "log");
  const auto j = nlohmann::json::parse(ReadText(dir / "o" / "optbench.json"));
  EXPECT_EQ(j["statistics"].size(), 4u);
  EXPECT_EQ(j["settings"]["budgets"]["2"], 100);
  EXPECT_TRUE(j["iao_vs_ao"].empty());  // no AO in the run
  EXPECT_TRUE(fs::exists(dir / "o" / "convergence_cec14_f8_d2.svg"));
}

TEST(OptbenchCli, BadFlagsExitTwoNamingTheFlagAndTheValue) {
  const fs::path dir = FreshDir("flags");
  const std::string out = (dir / "o").string();
  const struct {
    std::vector<std::string> args;
    std::vector<std::string> says;
  } cases[] = {
      {{"--seeds", "0"}, {"--seeds = 0", "[1, 1000]"}},
      {{"--seeds", "-3"}, {"--seeds = -3"}},
      {{"--functions", "nope"}, {"--functions = \"nope\"", "sphere", "cec14_f1", "classic"}},
      {{"--functions", "sphere,,levy"}, {"--functions"}},
      {{"--algorithms", "IAO,NSGA"}, {"--algorithms = \"NSGA\"", "CMA-ES"}},
      {{"--dims", "7"}, {"--dims = 7", "10, 20, 30"}},
      {{"--dims", "2", "--functions", "cec14_f17"}, {"--dims = 2"}},
      {{"--budget-per-dim", "1e3"}, {"--budget-per-dim = 1e3"}},
      {{"--threads", "0"}, {"--threads = 0", "[1, 64]"}},
      {{"--functions", "sphere,sphere"}, {"--functions", "each name once"}},
  };
  int i = 0;
  for (const auto& c : cases) {
    std::vector<std::string> args = {"optbench", "--quick"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", out});
    const fs::path log = dir / std::string("l").append(std::to_string(i++));
    EXPECT_EQ(Tricert(args, log), 2) << c.args[0] << ": " << ReadText(log);
    for (const auto& s : c.says) EXPECT_NE(ReadText(log).find(s), std::string::npos) << s << " in: " << ReadText(log);
    EXPECT_FALSE(fs::exists(out)) << "nothing is written for a bad flag";
  }
  EXPECT_EQ(Tricert({"optbench", "--quick"}, dir / "noout"), 2);  // --out is required
  EXPECT_NE(ReadText(dir / "noout").find("--out"), std::string::npos);
}

}  // namespace
