// `tricert tune` end to end through the built binary (TRICERT_BINARY): a tiny budget on
// paper_case1's roll channel writes every file, the gains it writes load into a scenario
// and fly, and a bad flag exits 2 naming it. Run from the repository root
// (tests/CMakeLists.txt), so the shipped scenarios are given as scenarios/....

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/common/files.h"

namespace {

namespace fs = std::filesystem;
using tricert::testing::ReadText;

fs::path FreshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) /
                       (std::string("tricert_tune_cli_") + info->name() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct CliRun {
  int exit_code{-1};
  std::string out, err;
};

CliRun Tricert(const std::vector<std::string>& args, const fs::path& dir) {
  std::string cmd = Quote(TRICERT_BINARY);
  for (const auto& a : args) cmd.append(1, ' ').append(Quote(a));
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  cmd.append(" > ").append(Quote(out.string())).append(" 2> ").append(Quote(err.string()));
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

std::string Describe(const CliRun& r) {
  return "exit " + std::to_string(r.exit_code) + "\n--- stdout\n" + r.out + "--- stderr\n" + r.err;
}

TEST(TuneCliTest, ATinyRollTuningWritesEveryFileAndItsGainsLoadAndFly) {
  const fs::path dir = FreshDir();
  const fs::path out = dir / "tune";
  // GIVEN/WHEN tricert tune on paper_case1's roll with 60 evaluations
  const CliRun r = Tricert({"tune", "scenarios/paper_case1.toml", "--channel", "roll", "--budget", "60", "--seed", "3",
                            "--threads", "2", "--name", "TUNED", "--out", out.string()},
                           dir);
  // THEN it exits 0, prints the summary and writes the five files
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("roll"), std::string::npos) << Describe(r);
  for (const char* f : {"gains.toml", "tune.json", "convergence.csv", "convergence.svg", "table3.md"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  // AND tune.json holds the channel's search: 60 evaluations, their history, the boxes
  const auto doc = nlohmann::json::parse(ReadText(out / "tune.json"));
  EXPECT_EQ(doc.at("schema"), "tricert.tune/1");
  ASSERT_EQ(doc.at("channels").size(), 1u);
  const auto& ch = doc.at("channels")[0];
  EXPECT_EQ(ch.at("channel"), "roll");
  EXPECT_EQ(ch.at("evaluations"), 60);
  EXPECT_EQ(ch.at("history").size(), 60u);
  EXPECT_EQ(ch.at("stop"), "budget");
  EXPECT_EQ(ch.at("box").at("l")[0], 1.0);
  EXPECT_EQ(ch.at("before").at("c_a"), 10.0);
  EXPECT_EQ(ch.at("paper_table3").at("c_a"), 7.4261);
  EXPECT_EQ(doc.at("seed"), 3);
  // AND the convergence table has a row per evaluation, the plot is an SVG, table3.md the
  // paper's layout
  const std::string csv = ReadText(out / "convergence.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);
  EXPECT_EQ(csv.rfind("evaluation,roll\n", 0), 0u) << csv.substr(0, 40);
  EXPECT_NE(ReadText(out / "convergence.svg").find("<svg"), std::string::npos);
  const std::string table = ReadText(out / "table3.md");
  for (const char* s : {"| c_a (c1) | 10 | 7.4261 |", "Paper after IAO (Table 3)", "tau_s (tau1)", "rho [1/s]"}) {
    EXPECT_NE(table.find(s), std::string::npos) << s << "\n" << table;
  }
  // AND gains.toml says how to reproduce it, and a scenario loading it flies the set
  const std::string gains = ReadText(out / "gains.toml");
  EXPECT_NE(gains.find("# Reproduce: tricert tune scenarios/paper_case1.toml --channel roll --budget 60 --seed 3"),
            std::string::npos)
      << gains;
  std::string scenario = ReadText("scenarios/paper_case1.toml");
  const std::string key = "default_gains = \"IAOBS\"\n";
  ASSERT_NE(scenario.find(key), std::string::npos);
  scenario.replace(scenario.find(key), key.size(), "default_gains = \"TUNED\"\n");
  const std::string files = "gain_files = [\"gains/paper_case1_iaobs.toml\"]\n";  // the shipped IAOBS's, not beside dir
  ASSERT_NE(scenario.find(files), std::string::npos);
  scenario.replace(scenario.find(files), files.size(), "gain_files = [\"tune/gains.toml\"]\n");
  {
    std::ofstream f(dir / "case1_tuned.toml");
    f << scenario;
  }
  const CliRun sim = Tricert({"simulate", (dir / "case1_tuned.toml").string(), "--require", "BLF", "--out",
                              (dir / "flight").string()},
                             dir);
  EXPECT_EQ(sim.exit_code, 0) << Describe(sim);
  const auto result = nlohmann::json::parse(ReadText(dir / "flight" / "result.json"));
  EXPECT_NE(result.dump().find("TUNED"), std::string::npos);
}

TEST(TuneCliTest, ABadFlagExitsTwoNamingIt) {
  const fs::path dir = FreshDir();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--budget", "0"}, "--budget = 0: expected an integer in [1, 10000000]"},
      {{"--budget", "-5"}, "--budget = -5"},
      {{"--channel", "elevator"}, "--channel = \"elevator\""},
      {{"--algorithm", "PSO"}, "--algorithm = \"PSO\""},
      {{"--threads", "65"}, "--threads = 65"},
      {{"--seed", "x1"}, "--seed = x1"},
      {{"--name", "../x"}, "--name = \"../x\""},
      {{"--name", "BS"}, "--name = \"BS\""},
  };
  for (const auto& [flags, expected] : cases) {
    std::vector<std::string> args = {"tune", "scenarios/paper_case1.toml", "--out", (dir / "out").string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = Tricert(args, dir);
    EXPECT_EQ(r.exit_code, 2) << flags[0] << "\n" << Describe(r);
    EXPECT_NE(r.err.find(expected), std::string::npos) << expected << "\n" << Describe(r);
    EXPECT_FALSE(fs::exists(dir / "out" / "tune.json")) << flags[0];
  }
  // A scenario without [tune], and a channel the plant does not fly
  CliRun r = Tricert({"tune", "scenarios/hover_certify.toml", "--out", (dir / "out").string()}, dir);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("no [tune] table"), std::string::npos) << Describe(r);
}

}  // namespace
