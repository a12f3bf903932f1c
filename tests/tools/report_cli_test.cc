// `tricert report` on the command line: bad input is exit 2 before anything runs, with the
// file's line and column; --from refuses what is not a report document; nothing is written
// for refused input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliResult {
  int rc;
  std::string err;
};

CliResult Tricert(const std::string& args, const fs::path& dir) {
  const int rc = std::system((std::string(TRICERT_BINARY) + " " + args + " > " + (dir / "out.txt").string() + " 2> " +
                              (dir / "err.txt").string()).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, Read(dir / "err.txt")};
}

fs::path Fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("tricert_report_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ReportCliTest, AnInapplicableFieldIsExit2WithItsPositionAndNothingRuns) {
  const fs::path d = Fresh("field");
  std::ofstream(d / "r.toml") << "name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"firmware_check\"\nsamples = 100\n";
  const CliResult r = Tricert("report " + (d / "r.toml").string() + " --out " + (d / "out").string(), d);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("r.toml:5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such field on a 'firmware_check' stage"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(ReportCliTest, AStageWithABadScenarioIsRefusedBeforeAnyStageRuns) {
  const fs::path d = Fresh("gains");
  std::ofstream(d / "r.toml") << "name = \"r\"\n[[stage]]\nid = \"a\"\nkind = \"gains\"\nscenario = \"" TRICERT_SOURCE_DIR
                                 "/scenarios/paper_case1.toml\"\n[[stage]]\nid = \"b\"\nkind = \"gains\"\nscenario = \"" TRICERT_SOURCE_DIR
                                 "/scenarios/paper_case1.toml\"\ngains = \"NOPE\"\n";
  const CliResult r = Tricert("report " + (d / "r.toml").string() + " --out " + (d / "out").string(), d);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("stage 'b'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("NOPE"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "result.json"));
}

TEST(ReportCliTest, FromRefusesADocumentOfAnotherSchema) {
  const fs::path d = Fresh("from");
  std::ofstream(d / "result.json") << "{\"schema\": \"tricert.simulate/3\"}\n";
  const CliResult r = Tricert("report --from " + (d / "result.json").string() + " --out " + (d / "out").string(), d);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("expected \"tricert.report/1\""), std::string::npos) << r.err;
}

}  // namespace
