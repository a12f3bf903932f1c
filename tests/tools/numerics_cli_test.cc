// End-to-end tests of `tricert numerics` (the built binary, TRICERT_BINARY): its six files,
// the determinism of numerics.json, and its flags' validation.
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
  const fs::path dir = fs::path(::testing::TempDir()) / ("tricert_numerics_" + tag + "_" + std::to_string(::getpid()));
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

TEST(NumericsCli, WritesItsFilesAndTheSameJsonForTheSameSeed) {
  const fs::path dir = FreshDir("files");
  const std::vector<std::string> base = {"numerics", "scenarios/paper_case1.toml", "--samples", "100", "--seed", "7"};
  auto args = base;
  args.insert(args.end(), {"--out", (dir / "a").string()});
  ASSERT_EQ(Tricert(args, dir / "a.log"), 0) << ReadText(dir / "a.log");
  args = base;
  args.insert(args.end(), {"--out", (dir / "b").string()});
  ASSERT_EQ(Tricert(args, dir / "b.log"), 0) << ReadText(dir / "b.log");
  for (const char* f : {"numerics.json", "numerics.md", "histograms.csv", "worst_inputs.csv", "hazards.csv", "closed_loop.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
  }
  const std::string a = ReadText(dir / "a" / "numerics.json");
  EXPECT_EQ(a, ReadText(dir / "b" / "numerics.json"));
  const auto j = nlohmann::json::parse(a);
  EXPECT_EQ(j["schema"], "tricert.numerics/1");
  EXPECT_EQ(j["samples"], 100);
  EXPECT_EQ(j["seed"], 7);
  ASSERT_EQ(j["types"].size(), 2u);
  EXPECT_EQ(j["types"][0]["type"], "float32");
  EXPECT_EQ(j["types"][1]["type"], "q15_16");
  EXPECT_EQ(j["types"][0]["closed_loop"].size(), 4u);  // IAOBS_PAPER, BS, IAOBS, PID
  EXPECT_NE(ReadText(dir / "a.log").find("| moments |"), std::string::npos);  // the summary is printed
}

TEST(NumericsCli, BadFlagsExitTwoNamingTheFlag) {
  const fs::path dir = FreshDir("flags");
  EXPECT_EQ(Tricert({"numerics", "scenarios/paper_case1.toml", "--samples", "-1", "--out", (dir / "o").string()}, dir / "l1"), 2);
  EXPECT_NE(ReadText(dir / "l1").find("--samples"), std::string::npos) << ReadText(dir / "l1");
  EXPECT_EQ(Tricert({"numerics", "scenarios/paper_case1.toml", "--samples", "20000000", "--out", (dir / "o").string()}, dir / "l2"), 2);
  EXPECT_EQ(Tricert({"numerics", "scenarios/paper_case1.toml", "--seed", "x", "--out", (dir / "o").string()}, dir / "l3"), 2);
  EXPECT_NE(ReadText(dir / "l3").find("--seed"), std::string::npos);
  EXPECT_EQ(Tricert({"numerics", "scenarios/paper_case1.toml"}, dir / "l4"), 2);  // --out is required
}

}  // namespace
