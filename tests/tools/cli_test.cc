// Tests of the command-line program tools/tricert (the built binary, TRICERT_BINARY): the
// subcommands, their outputs and the exit codes 0 pass, 1 fail, 2 bad input,
// 3 inconclusive. Run from the repository root (tests/CMakeLists.txt), so the shipped
// scenarios are given as scenarios/....

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/common/compare.h"
#include "tests/common/files.h"

namespace {

namespace fs = std::filesystem;
using tricert::testing::CompareNear;
using tricert::testing::ReadText;
using tricert::testing::ScenarioText;

const char* const kChannels[6] = {"altitude", "x", "y", "roll", "pitch", "yaw"};
const std::string kCase1 = "scenarios/paper_case1.toml";


void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// A fresh folder under TempDir(), unique per test (and per process).
fs::path FreshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("tricert_cli_") + info->test_suite_name() + "_" + info->name() +
                     "_" + std::to_string(::getpid());
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::path(::testing::TempDir()) / name;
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
  std::string out;
  std::string err;
};

/// Runs `tricert <args...>` with stdout and stderr captured in files of `dir`.
CliRun Tricert(const std::vector<std::string>& args, const fs::path& dir) {
  std::string cmd = Quote(TRICERT_BINARY);
  // (appended piecewise: GCC 12's -Wrestrict misfires on " " + std::string)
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

/// The text of paper_case1.toml with `from` (which must occur exactly once) replaced.
::testing::AssertionResult Edited(const std::string& from, const std::string& to, std::string* text) {
  *text = ScenarioText(kCase1);
  const auto at = text->find(from);
  if (at == std::string::npos || text->find(from, at + 1) != std::string::npos) {
    return ::testing::AssertionFailure() << "\"" << from << "\" does not occur exactly once in " << kCase1;
  }
  text->replace(at, from.size(), to);
  return ::testing::AssertionSuccess();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

// ---------------------------------------------------------------------------------------

TEST(CliTest, HelpAndVersionExitZero) {
  const fs::path dir = FreshDir();
  // GIVEN/WHEN --help THEN exit 0 and the subcommands and exit codes are listed
  const CliRun help = Tricert({"--help"}, dir);
  EXPECT_EQ(help.exit_code, 0) << Describe(help);
  for (const char* s : {"simulate", "check-gains", "run", "Exit codes"}) {
    EXPECT_NE(help.out.find(s), std::string::npos) << s << "\n" << Describe(help);
  }
  // GIVEN/WHEN --version THEN exit 0 and "tricert <version> (<revision>)"
  const CliRun version = Tricert({"--version"}, dir);
  EXPECT_EQ(version.exit_code, 0) << Describe(version);
  EXPECT_EQ(version.out.rfind("tricert ", 0), 0u) << Describe(version);
  EXPECT_NE(version.out.find("("), std::string::npos) << Describe(version);
}

TEST(CliTest, UsageErrorsExitTwo) {
  const fs::path dir = FreshDir();
  // No subcommand, an unknown mode, a missing --out, a missing file: all bad input.
  EXPECT_EQ(Tricert({}, dir).exit_code, 2);
  EXPECT_EQ(Tricert({"simulate", kCase1, "--mode", "hybrid", "--out", (dir / "o").string()}, dir).exit_code, 2);
  EXPECT_EQ(Tricert({"simulate", kCase1}, dir).exit_code, 2);
  const CliRun missing = Tricert({"simulate", "scenarios/no_such_file.toml", "--out", (dir / "o").string()}, dir);
  EXPECT_EQ(missing.exit_code, 2) << Describe(missing);
  EXPECT_NE(missing.err.find("scenarios/no_such_file.toml"), std::string::npos) << Describe(missing);
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(CliTest, SimulateCase1WritesTrajectoryAndResult) {
  const fs::path dir = FreshDir();
  const fs::path out = dir / "case1";
  // GIVEN the shipped Case 1 WHEN `tricert simulate` flies it (its default: IAOBS, sampled)
  const CliRun r = Tricert({"simulate", kCase1, "--out", out.string()}, dir);
  // THEN exit 1: every barrier holds, but the first second's moments are beyond what the
  // vehicle's rotors give (ATTAIN, doc 01 s8), and every requirement decides by default
  ASSERT_EQ(r.exit_code, 1) << Describe(r);
  EXPECT_NE(r.out.find("verdict: fail (barriers: pass)"), std::string::npos) << Describe(r);
  ASSERT_TRUE(fs::exists(out / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(out / "result.json"));

  // trajectory.csv: a header with the named columns, one row per 10 ms sample of 12 s.
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  const auto columns = SplitCsvLine(header);
  auto column = [&](const std::string& name) {
    return static_cast<long>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  for (const char* name : {"t_s", "e1_ratio_x", "dhat_altitude", "u1_N"}) {
    EXPECT_LT(column(name), static_cast<long>(columns.size())) << "no column " << name << " in " << header;
  }
  EXPECT_EQ(columns.front(), "t_s");
  const long ratio_x = column("e1_ratio_x");
  ASSERT_LT(ratio_x, static_cast<long>(columns.size()));
  std::string line;
  long rows = 0;
  double max_ratio_x = 0.0, last_t = -1.0;
  while (std::getline(csv, line)) {
    const auto cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), columns.size()) << "row " << rows;
    last_t = std::stod(cells[0]);
    max_ratio_x = std::max(max_ratio_x, std::abs(std::stod(cells[static_cast<std::size_t>(ratio_x)])));
    ++rows;
  }
  EXPECT_EQ(rows, 1201);
  EXPECT_TRUE(CompareNear(last_t, 12.0, 1e-12, 0.0));

  // result.json: the verdict and every channel's summary.
  const auto j = nlohmann::json::parse(ReadText(out / "result.json"));
  EXPECT_EQ(j["schema"], "tricert.simulate/3");
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["barrier_verdict"], "pass");
  EXPECT_EQ(j["gains"], "IAOBS");
  EXPECT_EQ(j["mode"], "sampled");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["integration"]["ok"], true);
  ASSERT_TRUE(j["channels"].is_object());
  EXPECT_EQ(j["channels"].size(), 6u);
  for (const char* ch : kChannels) {
    SCOPED_TRACE(ch);
    ASSERT_TRUE(j["channels"].contains(ch));
    const auto& c = j["channels"][ch];
    ASSERT_TRUE(c["max_barrier_ratio"].is_number());
    EXPECT_GE(c["max_barrier_ratio"].get<double>(), 0.0);
    EXPECT_LT(c["max_barrier_ratio"].get<double>(), 1.0);
    EXPECT_TRUE(c.contains("first_violation_s"));
    EXPECT_TRUE(c["first_violation_s"].is_null());
    ASSERT_TRUE(c["rms_error"].is_number());
    EXPECT_GT(c["rms_error"].get<double>(), 0.0);
  }
  // The two files tell the same story: the CSV's max |e1_ratio_x| is the JSON's.
  EXPECT_TRUE(CompareNear(max_ratio_x, j["channels"]["x"]["max_barrier_ratio"].get<double>(), 1e-15, 0.0));
  // AND verdict.json's verdict is result.json's (one verdict, computed once)
  const auto v = nlohmann::json::parse(ReadText(out / "verdict.json"));
  EXPECT_EQ(v["verdict"], j["verdict"]);
}

TEST(CliTest, RequireChoosesTheRequirementsThatDecide) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1 IAOBS (fails ATTAIN only) WHEN only the barriers and the budget decide
  const CliRun r = Tricert({"simulate", kCase1, "--require", "BLF,INT-BUDGET", "--out", (dir / "o").string()}, dir);
  // THEN exit 0, and ATTAIN is still reported as a failure that does not decide
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const auto v = nlohmann::json::parse(ReadText(dir / "o" / "verdict.json"));
  EXPECT_EQ(v["verdict"], "pass");
  bool attain = false;
  for (const auto& q : v["requirements"]) {
    if (q["id"] == "ATTAIN") {
      attain = true;
      EXPECT_EQ(q["verdict"], "fail");
      EXPECT_EQ(q["required"], false);
    }
  }
  EXPECT_TRUE(attain);
  // AND an unknown requirement is bad input, named, before any flight
  const CliRun bad = Tricert({"simulate", kCase1, "--require", "BLF,WING", "--out", (dir / "p").string()}, dir);
  EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
  EXPECT_NE(bad.err.find("\"WING\""), std::string::npos) << Describe(bad);
  EXPECT_FALSE(fs::exists(dir / "p"));
}

TEST(CliTest, ReportedBarrierRatiosAreTheTrajectorysForEveryController) {
  // GIVEN Case 1 WHEN flown with each controller (the PID's status bits once collided with
  // the "released" mask and switched its attitude checks off)
  for (const char* gains : {"IAOBS", "IAOBS_PAPER", "BS", "PID"}) {
    SCOPED_TRACE(gains);
    const fs::path dir = FreshDir();
    const CliRun r = Tricert({"simulate", kCase1, "--gains", gains, "--out", (dir / "o").string()}, dir);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << Describe(r);
    // THEN every channel's max_barrier_ratio in result.json is the max |e1_ratio_<ch>| of
    // trajectory.csv
    std::ifstream csv(dir / "o" / "trajectory.csv");
    std::string header;
    ASSERT_TRUE(std::getline(csv, header));
    const auto columns = SplitCsvLine(header);
    std::vector<std::size_t> col;
    for (const char* ch : kChannels) {
      const auto at = std::find(columns.begin(), columns.end(), std::string("e1_ratio_") + ch);
      ASSERT_NE(at, columns.end()) << ch;
      col.push_back(static_cast<std::size_t>(at - columns.begin()));
    }
    std::vector<double> max_ratio(col.size(), 0.0);
    for (std::string line; std::getline(csv, line);) {
      const auto cells = SplitCsvLine(line);
      for (std::size_t i = 0; i < col.size(); ++i) max_ratio[i] = std::max(max_ratio[i], std::abs(std::stod(cells[col[i]])));
    }
    const auto j = nlohmann::json::parse(ReadText(dir / "o" / "result.json"));
    for (std::size_t i = 0; i < col.size(); ++i) {
      EXPECT_TRUE(CompareNear(j["channels"][kChannels[i]]["max_barrier_ratio"].get<double>(), max_ratio[i], 1e-15, 0.0))
          << kChannels[i];
    }
  }
}

TEST(CliTest, SimulateContinuousMode) {
  const fs::path dir = FreshDir();
  const fs::path out = dir / "case1_continuous";
  // GIVEN Case 1 WHEN flown with --mode continuous --gains BS, the barriers alone deciding
  // (BS fails GAIN: rho = 0) THEN exit 0 and the result says so
  const CliRun r = Tricert({"simulate", kCase1, "--mode", "continuous", "--gains", "BS", "--require", "BLF", "--out",
                            out.string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const auto j = nlohmann::json::parse(ReadText(out / "result.json"));
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_EQ(j["mode"], "continuous");
  EXPECT_EQ(j["gains"], "BS");
  // AND continuous_method = "auto" found the loop not stiff and chose Adams, saying why
  EXPECT_EQ(j["integration"]["method"], "CVODE adams");
  EXPECT_EQ(j["integration"]["configured_method"], "auto");
  const auto& choice = j["integration"]["method_choice"];
  EXPECT_EQ(choice["method"], "adams");
  EXPECT_EQ(choice["stiff"], false);
  EXPECT_LT(choice["stiffness_index"].get<double>(), choice["threshold"].get<double>());
  EXPECT_NE(choice["reason"].get<std::string>().find("not stiff"), std::string::npos) << choice.dump();
  EXPECT_NE(r.out.find("integrator chosen"), std::string::npos) << Describe(r);
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST(CliTest, TheOtherModeIsComparedOnlyWithCompareModes) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1, the barriers deciding WHEN flown without and with --compare-modes
  const CliRun plain = Tricert({"simulate", kCase1, "--require", "BLF", "--out", (dir / "plain").string()}, dir);
  const CliRun both =
      Tricert({"simulate", kCase1, "--require", "BLF", "--compare-modes", "--out", (dir / "both").string()}, dir);
  ASSERT_EQ(plain.exit_code, 0) << Describe(plain);
  ASSERT_EQ(both.exit_code, 0) << Describe(both);
  // THEN only the second result has the other mode's comparison, and the verdict is the same
  const auto a = nlohmann::json::parse(ReadText(dir / "plain" / "result.json"));
  const auto b = nlohmann::json::parse(ReadText(dir / "both" / "result.json"));
  EXPECT_FALSE(a["integration_budget"].contains("other_mode")) << a["integration_budget"].dump();
  ASSERT_TRUE(b["integration_budget"].contains("other_mode")) << b["integration_budget"].dump();
  EXPECT_EQ(b["integration_budget"]["other_mode"]["mode"], "continuous");
  EXPECT_TRUE(a["integration_budget"].contains("tightened"));
  EXPECT_TRUE(a["integration_budget"].contains("second_method"));
  EXPECT_EQ(a["verdict"], b["verdict"]);
  EXPECT_EQ(a["integration_budget"]["decisive"], b["integration_budget"]["decisive"]);
  // AND run and compare take the flag too (and --help lists it)
  const CliRun help = Tricert({"run", "--help"}, dir);
  EXPECT_NE(help.out.find("--compare-modes"), std::string::npos) << Describe(help);
  const CliRun cmp_help = Tricert({"compare", "--help"}, dir);
  EXPECT_NE(cmp_help.out.find("--compare-modes"), std::string::npos) << Describe(cmp_help);
}

TEST(CliTest, SeedOptionOverridesTheFilesSeed) {
  const fs::path dir = FreshDir();
  // GIVEN Case 2 (seeded noise) WHEN flown with --seed 5 and with its own seed (1)
  const CliRun a = Tricert({"simulate", "scenarios/paper_case2.toml", "--seed", "5", "--out", (dir / "a").string()}, dir);
  const CliRun b = Tricert({"simulate", "scenarios/paper_case2.toml", "--out", (dir / "b").string()}, dir);
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  ASSERT_EQ(b.exit_code, 0) << Describe(b);
  // THEN the results name their seeds and the noisy flights differ
  const auto ja = nlohmann::json::parse(ReadText(dir / "a" / "result.json"));
  const auto jb = nlohmann::json::parse(ReadText(dir / "b" / "result.json"));
  EXPECT_EQ(ja["seed"], 5);
  EXPECT_EQ(jb["seed"], 1);
  EXPECT_EQ(ja["channels"].size(), 3u);  // position-only plant
  EXPECT_NE(ja["channels"]["x"]["rms_error"].get<double>(), jb["channels"]["x"]["rms_error"].get<double>());
}

/// The rho column of check-gains' table, per channel (channel c_a c_b l tau_s rho ...).
std::vector<std::pair<std::string, double>> RhoColumn(const std::string& out) {
  std::vector<std::pair<std::string, double>> rows;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string name;
    double c_a, c_b, l, tau, rho;
    if (!(ls >> name)) continue;
    if (std::find(std::begin(kChannels), std::end(kChannels), name) == std::end(kChannels)) continue;
    if (ls >> c_a >> c_b >> l >> tau >> rho) rows.emplace_back(name, rho);
  }
  return rows;
}

TEST(CliTest, CheckGainsBsFailsWithRhoZeroInEveryChannel) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1's BS set (l = 1 in every channel: l - 1 = 0, doc 01 s5)
  // WHEN check-gains runs THEN exit 1 and rho 0 for every channel
  const CliRun r = Tricert({"check-gains", kCase1, "--gains", "BS"}, dir);
  EXPECT_EQ(r.exit_code, 1) << Describe(r);
  const auto rows = RhoColumn(r.out);
  ASSERT_EQ(rows.size(), 6u) << Describe(r);
  for (const auto& [name, rho] : rows) EXPECT_EQ(rho, 0.0) << name;
  EXPECT_NE(r.out.find("verdict: fail"), std::string::npos) << Describe(r);
}

TEST(CliTest, CheckGainsIaobsPaperPasses) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1's IAOBS_PAPER set (Table 3 "after") WHEN check-gains runs THEN exit 0 and
  // rho > 0 everywhere: attitude rho = l - 1 = 0.3285, position rho = c_a = 1
  const CliRun r = Tricert({"check-gains", kCase1, "--gains", "IAOBS_PAPER"}, dir);
  EXPECT_EQ(r.exit_code, 0) << Describe(r);
  const auto rows = RhoColumn(r.out);
  ASSERT_EQ(rows.size(), 6u) << Describe(r);
  for (const auto& [name, rho] : rows) {
    const bool attitude = name == "roll" || name == "pitch" || name == "yaw";
    EXPECT_TRUE(CompareNear(rho, attitude ? 0.3285 : 1.0, 1e-4, 0.0)) << name;
  }
  EXPECT_NE(r.out.find("verdict: pass"), std::string::npos) << Describe(r);
}

// ---------------------------------------------------------------------------------------
// Bad scenario files: exit 2, stderr names the file and the field, nothing is written.

struct BadFile {
  const char* label;
  const char* from;
  const char* to;
  const char* field;  ///< what stderr must name
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.label; }

class CliBadScenarioTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(CliBadScenarioTest, ExitsTwoAndNamesTheField) {
  const BadFile& b = GetParam();
  const fs::path dir = FreshDir();
  // GIVEN paper_case1.toml with one bad edit, written to a file
  std::string text;
  ASSERT_TRUE(Edited(b.from, b.to, &text));
  const fs::path file = dir / (std::string(b.label) + ".toml");
  WriteText(file, text);
  for (const char* sub : {"simulate", "check-gains"}) {
    SCOPED_TRACE(sub);
    // WHEN tricert reads it
    std::vector<std::string> args{sub, file.string()};
    if (std::string(sub) == "simulate") args.insert(args.end(), {"--out", (dir / "out").string()});
    const CliRun r = Tricert(args, dir);
    // THEN exit 2 and stderr names the file and the field
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_NE(r.err.find("tricert: error: " + file.string() + ":"), std::string::npos) << Describe(r);
    EXPECT_NE(r.err.find(b.field), std::string::npos) << Describe(r);
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    PaperCase1Edits, CliBadScenarioTest,
    ::testing::Values(
        BadFile{"toml_syntax", "name = \"paper_case1\"\n", "name = \"paper_case1\n", "TOML syntax error"},
        BadFile{"wrong_type", "duration_s = 12.0", "duration_s = \"twelve\"", "scenario.duration_s"},
        BadFile{"negative_tau", "tau_s = 0.2265 }", "tau_s = -0.5 }", "gains.IAOBS_PAPER.attitude.tau_s"},
        BadFile{"kb_zero", "altitude_m = 0.5", "altitude_m = 0", "barrier.altitude_m"},
        BadFile{"initial_outside_barrier", "h_m = 9.7", "h_m = 9.0", "initial.h_m"},
        BadFile{"unknown_field", "{ c_a = 7.4261", "{ c_aa = 7.4261", "gains.IAOBS_PAPER.attitude.c_aa"}),
    [](const ::testing::TestParamInfo<BadFile>& info) { return std::string(info.param.label); });

TEST(CliTest, UnknownGainSetExitsTwo) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1 WHEN asked for a gain set it does not define THEN exit 2 naming it
  for (const char* sub : {"simulate", "check-gains"}) {
    SCOPED_TRACE(sub);
    std::vector<std::string> args{sub, kCase1, "--gains", "NOPE"};
    if (std::string(sub) == "simulate") args.insert(args.end(), {"--out", (dir / "out").string()});
    const CliRun r = Tricert(args, dir);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_NE(r.err.find("\"NOPE\""), std::string::npos) << Describe(r);
    EXPECT_NE(r.err.find("IAOBS"), std::string::npos) << Describe(r);
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(CliTest, AMetricsWindowAfterTheFlightIsBadInputNotAnInternalError) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1 (12 s) WHEN compared from t = 100 s (no sample in that window; this used to
  // fly every controller and then exit 3 "internal error" on ComputeMetrics'
  // std::invalid_argument)
  const CliRun r = Tricert({"compare", kCase1, "--from", "100", "--out", (dir / "cmp").string()}, dir);
  // THEN exit 2 with the library's message, and nothing is written
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("tricert: error: compare.window_start_s = 100 s: expected a value < 12 s"),
            std::string::npos) << Describe(r);
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << Describe(r);
  EXPECT_FALSE(fs::exists(dir / "cmp"));
}

TEST(CliTest, BarrierViolationExitsOne) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1 with 50 N of total thrust against 88 N of weight: the vehicle must sink
  std::string text;
  ASSERT_TRUE(Edited("thrust_max_N = 225.0", "thrust_max_N = 50.0", &text));
  const fs::path file = dir / "weak_thrust.toml";
  WriteText(file, text);
  // WHEN simulated THEN exit 1, verdict fail, the altitude's first violation is reported
  const fs::path out = dir / "out";
  const CliRun r = Tricert({"simulate", file.string(), "--out", out.string()}, dir);
  EXPECT_EQ(r.exit_code, 1) << Describe(r);
  const auto j = nlohmann::json::parse(ReadText(out / "result.json"));
  EXPECT_EQ(j["verdict"], "fail");
  ASSERT_TRUE(j["channels"]["altitude"]["first_violation_s"].is_number());
  EXPECT_GT(j["channels"]["altitude"]["first_violation_s"].get<double>(), 0.0);
  EXPECT_GE(j["channels"]["altitude"]["max_barrier_ratio"].get<double>(), 1.0);
  EXPECT_GT(j["actuators"]["thrust_saturated_s"].get<double>(), 0.0);
}

TEST(CliTest, IntegrationFailureExitsThree) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1 with one integrator step per sample interval
  std::string text;
  ASSERT_TRUE(Edited("rtol = 1e-8\n", "rtol = 1e-8\nmax_steps = 1\n", &text));
  const fs::path file = dir / "max_steps_1.toml";
  WriteText(file, text);
  // WHEN simulated THEN exit 3 (inconclusive) and the result carries SUNDIALS' message
  const fs::path out = dir / "out";
  const CliRun r = Tricert({"simulate", file.string(), "--out", out.string()}, dir);
  EXPECT_EQ(r.exit_code, 3) << Describe(r);
  const auto j = nlohmann::json::parse(ReadText(out / "result.json"));
  EXPECT_EQ(j["verdict"], "inconclusive");
  EXPECT_EQ(j["integration"]["ok"], false);
  EXPECT_NE(j["integration"]["message"].get<std::string>().find("mxstep"), std::string::npos);
}

TEST(CliTest, CompareWritesTheControllerTable) {
  // GIVEN Case 1 (IAOBS_PAPER, BS inline, IAOBS from its gain file, and [pid])
  const fs::path dir = FreshDir();
  // WHEN compared over the steady state
  const CliRun r = Tricert({"compare", kCase1, "--from", "4", "--out", (dir / "cmp").string()}, dir);
  // THEN it exits 0, prints a row per controller and channel, and writes the CSV (header +
  // 4 x 6 rows), the JSON and one result folder per controller
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (const char* c : {"IAOBS_PAPER", "BS", "IAOBS", "PID"}) {
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
    EXPECT_TRUE(fs::exists(dir / "cmp" / c / "result.json")) << c;
  }
  const std::string csv = ReadText(dir / "cmp" / "compare.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 6) << csv;
  EXPECT_EQ(csv.rfind("controller,channel,unit,e0,iae,itae,rms,max_abs,overshoot", 0), 0u) << csv;
  const auto j = nlohmann::json::parse(ReadText(dir / "cmp" / "compare.json"));
  EXPECT_EQ(j["schema"], "tricert.compare/1");
  EXPECT_EQ(j["rows"].size(), 24u);
}

TEST(CliTest, TrimReportsHoverAndLevelTrimsOrTheBindingLimit) {
  const fs::path dir = FreshDir();
  // GIVEN the full-vehicle scenario WHEN trimmed at 18 m/s THEN it converges and exits 0
  const CliRun ok = Tricert({"trim", "scenarios/paper_case1_full.toml", "--airspeed", "18"}, dir);
  ASSERT_EQ(ok.exit_code, 0) << Describe(ok);
  EXPECT_NE(ok.out.find("delta = +12.6"), std::string::npos) << ok.out;  // doc 01 s8's asymmetry
  // WHEN asked for 110 m/s THEN it says which limit binds and exits 1
  const CliRun no = Tricert({"trim", "scenarios/paper_case1_full.toml", "--airspeed", "110"}, dir);
  EXPECT_EQ(no.exit_code, 1) << Describe(no);
  EXPECT_NE(no.out.find("front rotor at max speed"), std::string::npos) << no.out;
}

TEST(CliTest, ProveClosesForIaobsRollAndRefutesRhoAboveWhatTheGainsAllow) {
  const fs::path dir = FreshDir();
  // GIVEN Case 1's IAOBS_PAPER roll channel (Table 3) WHEN proved with the paper's rho and M
  // THEN exit 0 and proof.json says proved, with every box proved and the largest closing rho
  // above the paper's
  const CliRun ok = Tricert({"prove", kCase1, "--channel", "roll", "--gains", "IAOBS_PAPER", "--search-iterations", "4",
                             "--out", (dir / "ok").string()},
                            dir);
  ASSERT_EQ(ok.exit_code, 0) << Describe(ok);
  const auto j = nlohmann::json::parse(ReadText(dir / "ok" / "proof.json"));
  EXPECT_EQ(j["verdict"], "proved");
  EXPECT_EQ(j["result"]["refuted_boxes"], 0);
  EXPECT_EQ(j["result"]["inconclusive_boxes"], 0);
  EXPECT_GT(j["result"]["proved_boxes"].get<int>(), 0);
  EXPECT_GT(j["largest_closing_rho"].get<double>(), j["problem"]["paper_rho"].get<double>());
  EXPECT_TRUE(j["counterexample"].is_null());
  // AND each search states its closing value, the bracket still open above (below) it and
  // its steps, the first (the safe end) with the full box budget
  for (const char* key : {"rho_search", "m_search"}) {
    const auto& search = j[key];
    ASSERT_TRUE(search["open"].is_array()) << key;
    EXPECT_EQ(search["steps"].size(), 5u) << key;  // the safe end and 4 bisections
    EXPECT_EQ(search["steps"][0]["budget"], 200000) << key;
    EXPECT_LE(search["open"][0].get<double>(), search["open"][1].get<double>()) << key;
  }
  EXPECT_EQ(j["rho_search"]["closing"], j["largest_closing_rho"]);
  EXPECT_EQ(j["rho_search"]["open"][0], j["largest_closing_rho"]);
  EXPECT_EQ(j["m_search"]["closing"], j["smallest_closing_m"]);
  EXPECT_EQ(j["m_search"]["open"][1], j["smallest_closing_m"]);
  // WHEN rho is set to 3 c_a THEN a counterexample is reported and the exit code is 1
  const CliRun bad = Tricert({"prove", kCase1, "--channel", "roll", "--gains", "IAOBS_PAPER", "--rho", "22.3", "--search-iterations", "2",
                              "--out", (dir / "bad").string()},
                             dir);
  EXPECT_EQ(bad.exit_code, 1) << Describe(bad);
  const auto jb = nlohmann::json::parse(ReadText(dir / "bad" / "proof.json"));
  EXPECT_EQ(jb["verdict"], "refuted");
  EXPECT_GT(jb["counterexample"]["rigorous_lower"].get<double>(), 0.0);
  // AND an unknown channel is bad input
  EXPECT_EQ(Tricert({"prove", kCase1, "--channel", "rol", "--out", (dir / "x").string()}, dir).exit_code, 2);
  // AND Case 1's start is outside every certifiable set: its flight breaks the assumed
  // alpha'' bound, and the proof.json says so
  EXPECT_FALSE(j["certificate"]["flight"]["assumptions_held"].get<bool>());
  EXPECT_FALSE(j["certificate"]["at_rho_m"]["certified"].get<bool>());
}

TEST(CliTest, ProveCertifiesTheHoverFlightsRollBound) {
  // GIVEN the smooth hover of hover_certify.toml with the paper's set (IAOBS_PAPER, Table 3)
  // WHEN its roll channel is proved THEN the
  // largest-rho certificate holds: {V <= c} inside the box, |e1| <= bound < kb for all t, and
  // the flight kept |d'| <= xi, |alpha''| <= r_d
  const fs::path dir = FreshDir();
  const std::string hover = std::string(TRICERT_SOURCE_DIR) + "/scenarios/hover_certify.toml";
  const CliRun ok = Tricert({"prove", hover, "--channel", "roll", "--gains", "IAOBS_PAPER", "--search-iterations", "5", "--out",
                             dir.string()},
                            dir);
  ASSERT_EQ(ok.exit_code, 0) << Describe(ok);
  const auto j = nlohmann::json::parse(ReadText(dir / "proof.json"));
  const auto& c = j["certificate"];
  EXPECT_TRUE(c["flight"]["assumptions_held"].get<bool>());
  EXPECT_TRUE(c["at_largest_rho"]["certified"].get<bool>()) << c.dump(2);
  EXPECT_LT(c["at_largest_rho"]["e1_bound"].get<double>(), 0.35);
  EXPECT_FALSE(c["at_rho_m"]["certified"].get<bool>());  // the paper's rho is too small for it
}

TEST(CliTest, CertifyWritesTheCascadeCertificateAndRefusesBadFlags) {
  // GIVEN hover_certify WHEN certified THEN certificate.json holds CERT-<ch> for the six
  // channels and CERT-CASCADE, decided (exit 0 or 1), its verdict the exit code's
  const fs::path dir = FreshDir();
  const std::string hover = std::string(TRICERT_SOURCE_DIR) + "/scenarios/hover_certify.toml";
  const CliRun r = Tricert({"certify", hover, "--gains", "BS", "--out", dir.string()}, dir);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << Describe(r);
  const auto j = nlohmann::json::parse(ReadText(dir / "certificate.json"));
  EXPECT_EQ(j["schema"], "tricert.verdict/2");
  ASSERT_EQ(j["requirements"].size(), 7u);
  EXPECT_EQ(j["requirements"][3]["id"], "CERT-roll");
  EXPECT_EQ(j["requirements"][6]["id"], "CERT-CASCADE");
  EXPECT_EQ(j["verdict"], r.exit_code == 0 ? "pass" : "fail");
  EXPECT_NE(r.out.find("CERT-CASCADE"), std::string::npos) << Describe(r);
  // WHEN a flag is out of range THEN exit 2 naming it, nothing written
  const fs::path bad = FreshDir();
  const CliRun b = Tricert({"certify", hover, "--noise-sigmas", "0.5", "--out", bad.string()}, bad);
  EXPECT_EQ(b.exit_code, 2) << Describe(b);
  EXPECT_NE(b.err.find("--noise-sigmas"), std::string::npos) << Describe(b);
  EXPECT_FALSE(fs::exists(bad / "certificate.json"));
}

}  // namespace

namespace {

/// Starts `tricert <args...>` (stdout, stderr to /dev/null) and returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string bin = TRICERT_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(TRICERT_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// The seed a flight folder's three files say they hold; -1 where one disagrees.
long SeedOfSet(const fs::path& dir, const std::string& trajectory_a, const std::string& trajectory_b) {
  const auto r = nlohmann::json::parse(ReadText(dir / "result.json"));
  const auto v = nlohmann::json::parse(ReadText(dir / "verdict.json"));
  const std::string t = ReadText(dir / "trajectory.csv");
  const long seed = r["seed"].get<long>();
  if (v["run"]["seed"].get<long>() != seed) return -1;
  if (t != (seed == 1 ? trajectory_a : trajectory_b)) return -1;
  return seed;
}

}  // namespace

TEST(CliTest, AKilledFlightLeavesTheOldSetOrTheNewNeverAMix) {
  const fs::path dir = FreshDir();
  const fs::path out = dir / "flight";
  // GIVEN two flights of Case 2 that differ (seeds 1 and 2), shortened to 6 s, each written
  // once for reference
  std::string text = ScenarioText("scenarios/paper_case2.toml");
  const std::string from = "duration_s = 12.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "duration_s = 6.0");
  const std::string file = (dir / "short.toml").string();
  WriteText(file, text);
  const std::vector<std::string> a = {"simulate", file, "--seed", "1", "--out", out.string()};
  const std::vector<std::string> b = {"simulate", file, "--seed", "2", "--out", out.string()};
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(Tricert(b, dir).exit_code, 0);
  const auto t1 = std::chrono::steady_clock::now();
  const std::string trajectory_b = ReadText(out / "trajectory.csv");
  ASSERT_EQ(Tricert(a, dir).exit_code, 0);
  const auto t2 = std::chrono::steady_clock::now();
  const std::string trajectory_a = ReadText(out / "trajectory.csv");
  // The longer of the two runs: the kills below spread over 2.5 of it, so that under a
  // loaded machine (ctest -j) some still come after the swap.
  const double run_s = std::max(std::chrono::duration<double>(t1 - t0).count(),
                                std::chrono::duration<double>(t2 - t1).count());
  ASSERT_NE(trajectory_a, trajectory_b);
  // WHEN the seed-2 flight is killed (SIGKILL) at instants spread over its run, including
  // while it writes, again and again
  int old_sets = 0, new_sets = 0;
  constexpr int kKills = 12;
  for (int k = 0; k < kKills; ++k) {
    const long before = SeedOfSet(out, trajectory_a, trajectory_b);
    const long flown = before == 1 ? 2 : 1;
    const pid_t pid = Spawn(flown == 2 ? b : a);
    ::usleep(static_cast<useconds_t>(1e6 * run_s * 2.5 * (k + 1) / kKills));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    // THEN the folder holds one consistent set: the previous one or the new one
    const long seed = SeedOfSet(out, trajectory_a, trajectory_b);
    ASSERT_TRUE(seed == before || seed == flown) << "a mixed set after the kill at step " << k;
    (seed == flown ? new_sets : old_sets) += 1;
  }
  // AND both outcomes were seen (the kills came before and after the swap)
  EXPECT_GT(old_sets, 0);
  EXPECT_GT(new_sets, 0);
  // AND the next run cleans the dead runs' temporaries and locks
  ASSERT_EQ(Tricert(a, dir).exit_code, 0);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find("flight.tmp."), std::string::npos) << n;
    EXPECT_NE(n, "flight.lock");
  }
}

TEST(CliTest, SigintEndsAFlightCleanlyAndWritesNothing) {
  const fs::path dir = FreshDir();
  const fs::path out = dir / "flight";
  // GIVEN a long flight (the full-vehicle hover circle for 600 s, continuous, with its
  // budget reruns: tens of seconds)
  std::string text = ScenarioText(tricert::testing::kSourceDir + "/scenarios/paper_case1_full_hover.toml");
  const std::string from = "duration_s = 12.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "duration_s = 600.0");
  const fs::path scenario = dir / "long.toml";
  std::ofstream(scenario) << text;
  const pid_t pid = Spawn({"simulate", scenario.string(), "--mode", "continuous", "--out", out.string()});
  // Once its SIGINT handler is installed (/proc/PID/status SigCgt; the start-up time of the
  // binary varies with the machine's load and the libraries it loads), then into the flight.
  bool caught = false;
  for (int i = 0; i < 2000 && !caught; ++i) {
    std::ifstream st("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(st, line);) {
      if (line.rfind("SigCgt:", 0) == 0) caught = (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1u;
    }
    if (!caught) ::usleep(5000);
  }
  ASSERT_TRUE(caught) << "no SIGINT handler after 10 s";
  ::usleep(200000);
  // WHEN interrupted THEN it exits 128 + SIGINT, writes no folder and leaves no temporary
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find("flight"), std::string::npos) << e.path();
  }
}

TEST(CliTest, RunRefusesTwoScenariosThatWouldShareAFolder) {
  const fs::path dir = FreshDir();
  WriteText(dir / "copy.toml", ScenarioText(kCase1));
  const CliRun r = Tricert({"run", kCase1, (dir / "copy.toml").string(), "--out", (dir / "o").string()}, dir);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("expected distinct names"), std::string::npos) << Describe(r);
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(CliTest, RunGivesTheSameFlightsWhateverTheJobs) {
  // GIVEN the transition scenario (three gain sets, six flights) run one at a time and two at
  // a time
  const fs::path dir = FreshDir();
  const std::string scenario = "scenarios/transition.toml";
  const CliRun one = Tricert({"run", scenario, "--jobs", "1", "--out", (dir / "one").string()}, dir);
  const CliRun two = Tricert({"run", scenario, "--jobs", "2", "--out", (dir / "two").string()}, dir);
  ASSERT_EQ(one.exit_code, 0) << Describe(one);
  ASSERT_EQ(two.exit_code, 0) << Describe(two);
  // THEN every trajectory is the same to the bit, the table is the same, and the flights are
  // printed in the same order
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "one")) {
    if (e.path().filename() != "trajectory.csv") continue;
    const fs::path other = dir / "two" / fs::relative(e.path(), dir / "one");
    EXPECT_EQ(ReadText(e.path()), ReadText(other)) << other;
    ++compared;
  }
  EXPECT_EQ(compared, 6);
  const auto table = [](const std::string& out) {
    const auto at = out.find("scenario ");
    return out.substr(at, out.find("wrote", at) - at);
  };
  EXPECT_EQ(table(one.out), table(two.out));
  const auto order = [](const std::string& out) {
    std::string heads;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("transition  gains", 0) == 0) heads += line.substr(0, line.find("seed")) + "\n";
    }
    return heads;
  };
  EXPECT_EQ(order(one.out), order(two.out));
  EXPECT_FALSE(order(one.out).empty());
}

TEST(CliTest, EveryNumberAUserGivesIsCheckedBeforeAnyWork) {
  const fs::path dir = FreshDir();
  struct Case {
    std::vector<std::string> args;
    const char* says;
  };
  const std::string hover = "scenarios/hover_certify.toml";
  const std::string out = (dir / "o").string();
  const std::vector<Case> cases = {
      {{"simulate", kCase1, "--seed", "-1", "--out", out}, "--seed = -1: expected an integer in [0, 9223372036854775807]"},
      {{"simulate", kCase1, "--seed", "1e3", "--out", out}, "--seed = 1e3"},
      {{"simulate", kCase1, "--max-memory", "12Q", "--out", out}, "--max-memory = 12Q"},
      {{"prove", hover, "--rho", "-5", "--out", out}, "--rho = -5: expected a value >= 0"},
      {{"prove", hover, "--m", "inf", "--out", out}, "--m = inf"},
      {{"prove", hover, "--xi", "nan", "--out", out}, "--xi = nan"},
      {{"prove", hover, "--max-depth", "-3", "--out", out}, "--max-depth = -3"},
      {{"prove", hover, "--attack", "--attack-seed", "-1", "--out", out}, "--attack-seed = -1: expected an integer in [0, 9223372036854775807]"},
      {{"prove", "scenarios/paper_case2.toml", "--channel", "roll", "--out", out},
       "expected one of this scenario's channels (altitude, x, y)"},
      {{"trim", "scenarios/paper_case1_full.toml", "--airspeed", "-5"}, "--airspeed = -5: expected a value > 0"},
      {{"trim", "scenarios/paper_case1_full.toml", "--airspeed", "nan"}, "--airspeed = nan"},
      {{"compare", kCase1, "--from", "nan", "--out", out}, "--from = nan"},
      {{"compare", kCase1, "--from", "1e9", "--out", out}, "window_start_s = 1e+09"},
      {{"simulate", kCase1, "--out", ""}, "--out = \"\": expected a folder"},
      {{"run", kCase1, "--jobs", "0", "--out", out}, "--jobs = 0: expected an integer in [1, 64]"},
      {{"run", kCase1, "--jobs", "65", "--out", out}, "--jobs = 65: expected an integer in [1, 64]"},
      {{"run", kCase1, "--jobs", "two", "--out", out}, "--jobs = two"},
      {{"bogus"}, "unknown subcommand 'bogus'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    const CliRun r = Tricert(c.args, dir);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_NE(r.err.find(c.says), std::string::npos) << Describe(r);
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << Describe(r);
  }
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(CliTest, AFolderTricertDidNotWriteIsNotOverwritten) {
  const fs::path dir = FreshDir();
  fs::create_directories(dir / "mine");
  WriteText(dir / "mine" / "notes.txt", "keep");
  const CliRun r = Tricert({"simulate", "scenarios/paper_case2.toml", "--out", (dir / "mine").string()}, dir);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("tricert did not write"), std::string::npos) << Describe(r);
  EXPECT_EQ(ReadText(dir / "mine" / "notes.txt"), "keep");
}

// ---- PID on a transition scenario: refused by simulate, skipped by run and compare ----

/// scenarios/transition.toml with a [pid] table (paper_case1_full.toml's), in `dir`.
fs::path TransitionWithPid(const fs::path& dir) {
  std::string text = ScenarioText("scenarios/transition.toml");
  const std::string full = ScenarioText("scenarios/paper_case1_full.toml");
  const auto at = full.find("[pid]");
  EXPECT_NE(at, std::string::npos);
  text += "\n" + full.substr(at);
  const fs::path file = dir / "transition_pid.toml";
  WriteText(file, text);
  return file;
}

const std::string kNoTransitionPid = "the PID baseline has no transition";

TEST(CliTest, SimulateRefusesPidOnATransitionScenarioWithTheReason) {
  const fs::path dir = FreshDir();
  // GIVEN the transition scenario with a [pid] table WHEN simulated with --gains PID
  const fs::path out = dir / "out";
  const CliRun r = Tricert({"simulate", TransitionWithPid(dir).string(), "--gains", "PID", "--out", out.string()}, dir);
  // THEN bad input (exit 2) naming the reason, and nothing written
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--gains PID: expected a BLF gain set"), std::string::npos) << Describe(r);
  EXPECT_NE(r.err.find(kNoTransitionPid), std::string::npos) << Describe(r);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTest, CompareSkipsPidOnATransitionScenarioAndSaysWhy) {
  const fs::path dir = FreshDir();
  // GIVEN the transition scenario with a [pid] table WHEN compared
  const fs::path cmp = dir / "cmp";
  const CliRun r = Tricert({"compare", TransitionWithPid(dir).string(), "--out", cmp.string()}, dir);
  // THEN the BLF gain sets are flown, PID is listed as skipped with the reason (console and
  // compare.json), and it has no folder
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("PID: skipped (the transition manager flies the BLF channels; " + kNoTransitionPid + ")"), std::string::npos) << Describe(r);
  for (const char* c : {"IAOBS_PAPER", "BS", "IAOBS"}) EXPECT_TRUE(fs::exists(cmp / c / "result.json")) << c;
  EXPECT_FALSE(fs::exists(cmp / "PID"));
  const auto j = nlohmann::json::parse(ReadText(cmp / "compare.json"));
  ASSERT_TRUE(j["skipped"].contains("PID")) << j.dump(2);
  EXPECT_NE(j["skipped"]["PID"].get<std::string>().find(kNoTransitionPid), std::string::npos);
  EXPECT_EQ(j["verdicts"].size(), 3u);
}

TEST(CliTest, RunSkipsPidOnATransitionScenarioAndSaysWhy) {
  const fs::path dir = FreshDir();
  // GIVEN the transition scenario with a [pid] table WHEN run (every controller, both modes)
  const fs::path out = dir / "run";
  const CliRun r = Tricert({"run", TransitionWithPid(dir).string(), "--jobs", "2", "--out", out.string()}, dir);
  // THEN the six BLF flights fly, the PID is skipped with the reason, and has no folder
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("transition: PID skipped (the transition manager flies the BLF channels; " + kNoTransitionPid + ")"), std::string::npos) << Describe(r);
  for (const char* f : {"IAOBS-continuous", "IAOBS-sampled", "IAOBS_PAPER-continuous", "IAOBS_PAPER-sampled",
                        "BS-continuous", "BS-sampled"}) {
    EXPECT_TRUE(fs::exists(out / "transition" / f / "result.json")) << f;
  }
  EXPECT_FALSE(fs::exists(out / "transition" / "PID-sampled"));
  EXPECT_FALSE(fs::exists(out / "transition" / "PID-continuous"));
}
