// The Cortex-M7 harness run in qemu-system-arm (firmware/target/, firmware/firmware_check.h):
// exit statuses, the layout word refused, and the bit comparison on paper_case1's inputs.
// Skipped only when the cross tools were not found at configure time (the build then has
// no ELF to run).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "firmware/firmware_check.h"
#include "firmware/record_inputs.h"
#include "firmware/target/wire.h"
#include "sim/scenario.h"

namespace fw = tricert::firmware;
namespace fs = std::filesystem;

namespace {

#define REQUIRE_CROSS_TOOLS()                                                                 \
  if (fw::DefaultQemu().empty() || fw::FaultElf().empty()) {                                 \
    GTEST_SKIP() << "firmware: the cross tools were not found at configure time";            \
  }

fs::path FreshDir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("tricert_fw_qemu_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void Write(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

std::string ParamsFile(const fw::FlightParams& p, std::uint32_t layout) {
  std::string s;
  const std::uint32_t head[2] = {fw::kParamsMagic, layout};
  s.append(reinterpret_cast<const char*>(head), 8);
  s.append(reinterpret_cast<const char*>(&p), sizeof p);
  return s;
}

std::string InputsFile(const std::vector<fw::StepInput<double>>& in) {
  std::string s;
  for (const auto& d : in) {
    fw::StepInput<float> f = fw::ConvertInput<float>(d);
    fw::VisitInput(f, [&](const char*, float& x) { s.append(reinterpret_cast<const char*>(&x), 4); });
  }
  return s;
}

/// Runs `elf` in QEMU in `dir` on params.bin and inputs.bin; the exit status (124 on the
/// timeout of 60 s).
int RunHarness(const fs::path& elf, const fs::path& dir) {
  const std::string cmd = "cd '" + dir.string() + "' && timeout -s KILL 60 '" + fw::DefaultQemu().string() +
                          "' -M mps2-an500 -cpu cortex-m7 -nographic -monitor none -serial none -icount shift=0 "
                          "-semihosting-config enable=on,target=native,arg=harness,arg=params.bin,arg=inputs.bin,"
                          "arg=outputs.bin,arg=timing.bin -kernel '" + elf.string() + "' > qemu.log 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const tricert::sim::Scenario& Case1() {
  static const auto s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  return s;
}

fs::path Elf(const std::string& build) {
  for (const auto& b : fw::DefaultBuilds()) {
    if (b.name == build) return b.elf;
  }
  return {};
}

}  // namespace

TEST(Harness, ExitsZeroOnGoodInputsAndNonZeroOnThePlantedFault) {
  REQUIRE_CROSS_TOOLS();
  const auto dir = FreshDir("exit");
  const auto rec = fw::RecordInputs(Case1(), "");
  Write(dir / "params.bin", ParamsFile(fw::ParamsFor(Case1(), ""), fw::LayoutWord()));
  Write(dir / "inputs.bin", InputsFile({rec.begin(), rec.begin() + 20}));
  EXPECT_EQ(RunHarness(Elf("O2_contract_off"), dir), 0);
  EXPECT_EQ(fs::file_size(dir / "outputs.bin"), 20u * fw::kOutputWords * 4);
  // -DTRICERT_PLANT_FAULT=1: an undefined instruction in the step; the UsageFault handler
  // exits through semihosting with 100 + 6.
  EXPECT_EQ(RunHarness(fw::FaultElf(), dir), 106);
  std::ifstream log(dir / "qemu.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("UsageFault"), std::string::npos) << text;
  fs::remove_all(dir);
}

TEST(Harness, RefusesAWrongLayoutWordAndAPartialRecord) {
  REQUIRE_CROSS_TOOLS();
  const auto dir = FreshDir("layout");
  const auto rec = fw::RecordInputs(Case1(), "");
  Write(dir / "params.bin", ParamsFile(fw::ParamsFor(Case1(), ""), fw::LayoutWord() + 1));
  Write(dir / "inputs.bin", InputsFile({rec.begin(), rec.begin() + 3}));
  EXPECT_EQ(RunHarness(Elf("O2_contract_off"), dir), fw::kHarnessBadParams);
  Write(dir / "params.bin", ParamsFile(fw::ParamsFor(Case1(), ""), fw::LayoutWord()).substr(0, 100));
  EXPECT_EQ(RunHarness(Elf("O2_contract_off"), dir), fw::kHarnessBadParams);
  Write(dir / "params.bin", ParamsFile(fw::ParamsFor(Case1(), ""), fw::LayoutWord()));
  Write(dir / "inputs.bin", InputsFile({rec.begin(), rec.begin() + 3}) + "abcd");
  EXPECT_EQ(RunHarness(Elf("O2_contract_off"), dir), fw::kHarnessBadInputs);
  fs::remove_all(dir);
}

// With -ffp-contract=off on both sides, host float32 and the Cortex-M7 agree bit for bit
// except where newlib's libm differs from glibc's: the attitude command phi_d, theta_d
// (atan2f, asinf), by 1 ulp, and what those feed in the same step: the command filter's
// rates (next_s13, next_s15) and, for the PID, the roll and pitch moments, their rate-loop
// terms and integrators. Anything else, a status word, or a difference in a record whose
// libm outputs agree, fails.
TEST(FirmwareCheck, ContractionOffMatchesTheHostExceptTheListedLibmUlps) {
  REQUIRE_CROSS_TOOLS();
  const std::map<std::string, std::uint64_t> libm = {{"phi_d", 1}, {"theta_d", 1}};
  const std::set<std::string> propagated = {"next_s13", "next_s15", "Mx", "My", "v_phi", "v_theta", "next_s9", "next_s10"};
  fw::FirmwareCheckOptions o;
  o.builds.erase(std::remove_if(o.builds.begin(), o.builds.end(), [](const auto& b) { return b.contraction != "off"; }),
                 o.builds.end());
  ASSERT_EQ(o.builds.size(), 2u);
  o.repeat = 1;
  const auto dir = FreshDir("off");
  const auto r = fw::RunFirmwareCheck(Case1(), o, dir);
  EXPECT_EQ(r.verdict, tricert::verify::Verdict::kPass);
  for (const auto& b : r.builds) {
    ASSERT_EQ(b.runs.size(), 4u) << b.build.name;  // IAOBS_PAPER, BS, IAOBS, PID
    for (const auto& run : b.runs) {
      EXPECT_TRUE(run.failure.empty()) << run.failure;
      EXPECT_EQ(run.records, 1500);  // 1200 recorded + 300 envelope
      EXPECT_EQ(run.unexplained_records, 0) << b.build.name << " " << run.controller;
      EXPECT_EQ(run.step_allocations, 0u);
      EXPECT_GT(run.instructions_mean, 500);
      for (const auto& d : run.differences) {
        EXPECT_FALSE(d.status_word) << d.output;
        if (libm.count(d.output) != 0) {
          EXPECT_LE(d.max_ulps, libm.at(d.output)) << b.build.name << " " << run.controller << " " << d.output;
        } else {
          EXPECT_EQ(propagated.count(d.output), 1u) << b.build.name << " " << run.controller << " " << d.output
                                                    << " differs by " << d.max_ulps << " ulps";
        }
      }
    }
  }
  fs::remove_all(dir);
}

TEST(FirmwareCheck, ContractionFastDifferencesAreReported) {
  REQUIRE_CROSS_TOOLS();
  fw::FirmwareCheckOptions o;
  o.builds.erase(std::remove_if(o.builds.begin(), o.builds.end(), [](const auto& b) { return b.name != "O2_contract_fast"; }),
                 o.builds.end());
  o.envelope_inputs = 50;
  const auto dir = FreshDir("fast");
  const auto r = fw::RunFirmwareCheck(Case1(), o, dir);
  ASSERT_EQ(r.builds.size(), 1u);
  std::int64_t differing = 0;
  for (const auto& run : r.builds[0].runs) {
    EXPECT_TRUE(run.failure.empty()) << run.failure;
    for (const auto& d : run.differences) differing += d.differing;
  }
  EXPECT_GT(differing, 0);  // vfma.f32 rounds once where the host rounds twice
  std::ifstream f(dir / "firmware_check.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_FALSE(j["builds"][0]["runs"][0]["differences"].empty());
  EXPECT_NE(fw::FirmwareCheckMarkdown(r).find("## Differences"), std::string::npos);
  fs::remove_all(dir);
}

TEST(FirmwareCheckCli, NotRunWithItsExitCodeWhenTheElfsAreMissing) {
  const auto dir = FreshDir("cli");
  const std::string cmd = std::string("'") + TRICERT_BINARY + "' firmware-check " TRICERT_SOURCE_DIR
                          "/scenarios/paper_case1.toml --envelope 5 --firmware-dir /nonexistent --out '" +
                          (dir / "out").string() + "' > '" + (dir / "log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), fw::kExitNotRun);
  std::ifstream f(dir / "out" / "firmware_check.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["verdict"], "not_run");
  for (const auto& b : j["builds"]) EXPECT_EQ(b["verdict"], "not_run");
  fs::remove_all(dir);
}
