// firmware/firmware_check.h and record_inputs.h on the host alone (no emulator).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "firmware/firmware_check.h"
#include "firmware/record_inputs.h"
#include "firmware/target/wire.h"
#include "sim/scenario.h"

namespace fw = tricert::firmware;

namespace {
std::uint32_t Bits(float f) {
  std::uint32_t w = 0;
  std::memcpy(&w, &f, 4);
  return w;
}
std::filesystem::path FreshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("tricert_fw_unit_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d;
}
}  // namespace

TEST(UlpDistance, CountsFloatsBetweenAndTreatsNansAlike) {
  EXPECT_EQ(fw::UlpDistance(Bits(1.0f), Bits(1.0f)), 0u);
  EXPECT_EQ(fw::UlpDistance(Bits(1.0f), Bits(std::nextafter(1.0f, 2.0f))), 1u);
  EXPECT_EQ(fw::UlpDistance(Bits(0.0f), Bits(-0.0f)), 0u);
  // Across zero: the smallest subnormals on either side are 2 apart.
  EXPECT_EQ(fw::UlpDistance(Bits(std::numeric_limits<float>::denorm_min()), Bits(-std::numeric_limits<float>::denorm_min())), 2u);
  EXPECT_EQ(fw::UlpDistance(0x7FC00000u, 0xFFC00001u), 0u);  // two NaNs, different signs and payloads
  EXPECT_EQ(fw::UlpDistance(0x7FC00000u, Bits(1.0f)), std::numeric_limits<std::uint64_t>::max());
}

TEST(Wire, WordCountsAreWhatTheVisitorsVisit) {
  fw::StepInput<float> in{};
  int n = 0;
  fw::VisitInput(in, [&n](const char*, float&) { ++n; });
  EXPECT_EQ(n, fw::kInputWords);
  fw::StepOutput<float> out{};
  n = 0;
  fw::VisitOutput(out, [&n](const char*, float&) { ++n; }, [&n](const char*, std::uint32_t&) { ++n; });
  EXPECT_EQ(n, fw::kOutputWords);
}

TEST(RecordInputs, EverySampleOfPaperCase1WithItsStateAndTheWireRounding) {
  const auto s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  const auto rec = fw::RecordInputs(s, "");
  ASSERT_EQ(rec.size(), 1200u);  // 12 s at 100 Hz
  EXPECT_DOUBLE_EQ(rec[0].dt, 0.01);
  // The controller state moves (the state travels with each record).
  EXPECT_NE(rec[600].state, rec[0].state);
  // The first input's state is the controller's initial state for that measurement.
  const fw::FlightParams p = fw::ParamsFor(s, "");
  const fw::FlightStep<double> step(p);
  tricert::controller::Reference<double> ref;
  ref.pos = rec[0].pos;
  ref.pos_dot = rec[0].pos_dot;
  ref.yaw = rec[0].yaw;
  EXPECT_EQ(step.InitialState(rec[0].y, ref), rec[0].state);
  // One record's step gives the next record's state (sampled mode: no noise in Case 1).
  EXPECT_EQ(step(rec[10]).state, rec[11].state);
  // The wire's float32: every field rounded to nearest.
  const fw::StepInput<float> f = fw::ConvertInput<float>(rec[600]);
  EXPECT_EQ(f.y[6], static_cast<float>(rec[600].y[6]));
  EXPECT_EQ(f.state[13], static_cast<float>(rec[600].state[13]));
}

TEST(FirmwareCheck, WritesNotRunWhenTheElfIsAbsent) {
  const auto s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  fw::FirmwareCheckOptions o;
  o.qemu = "/bin/true";  // present, so that the missing ELF is the reason
  for (auto& b : o.builds) b.elf = "/nonexistent/harness_" + b.name + ".elf";
  o.envelope_inputs = 10;
  const auto dir = FreshDir("notrun");
  const auto r = fw::RunFirmwareCheck(s, o, dir);
  EXPECT_EQ(r.verdict, tricert::verify::Verdict::kNotRun);
  EXPECT_EQ(fw::FirmwareCheckExitCode(r.verdict), fw::kExitNotRun);
  for (const auto& b : r.builds) EXPECT_NE(b.reason.find("does not exist"), std::string::npos) << b.reason;
  std::ifstream f(dir / "firmware_check.json");
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["verdict"], "not_run");
  EXPECT_TRUE(std::filesystem::exists(dir / "firmware_check.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "IAOBS" / "inputs.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir / "IAOBS_PAPER" / "inputs.bin"));
  std::filesystem::remove_all(dir);
}

TEST(FirmwareCheck, RefusesBadOptions) {
  const auto s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  fw::FirmwareCheckOptions o;
  o.repeat = 0;
  EXPECT_THROW(fw::RunFirmwareCheck(s, o, FreshDir("bad")), tricert::ConfigError);
  o.repeat = 1;
  o.timeout_s = -1;
  EXPECT_THROW(fw::RunFirmwareCheck(s, o, FreshDir("bad")), tricert::ConfigError);
}
