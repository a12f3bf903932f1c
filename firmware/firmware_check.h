#pragma once
/// @file
/// `tricert firmware-check` (doc 05 "The real firmware build", issue 13): the Cortex-M7
/// harness (firmware/target/) run in qemu-system-arm -M mps2-an500 on a scenario's recorded
/// and envelope inputs, compared word for word with the host float32 emulation
/// (FlightStep<float> on the host, same inputs), with the instructions each step took
/// (QEMU -icount shift=0), flash and RAM (arm-none-eabi-size) and the stack depth.
///
/// Verdict (verify/verdict.h), per build and overall:
///  - not_run: qemu-system-arm or the build's ELF is missing (the reason is stated);
///  - fail: the harness did not exit 0 (a fault, a refused parameter file, a timeout), the
///    step allocated, a status word differs, or, in a build with -ffp-contract=off, an output
///    difference is not explained by newlib's libm (FirmwareCheckOptions::libm_ulps);
///  - pass otherwise. The -ffp-contract=fast builds' differences are reported, not judged
///    (fused multiply-adds round differently by design: what the contraction costs).
/// Overall: the worst of the builds that ran; not_run when none ran.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "verify/verdict.h"

namespace tricert::firmware {

/// One firmware build variant (an ELF of firmware/target/).
/// The flags every firmware build shares (firmware/target/arm-none-eabi.cmake sets them; this
/// is what reports name as the firmware's compiler flags, with each build's -O and
/// -ffp-contract).
inline constexpr const char* kFirmwareTargetFlags =
    "arm-none-eabi-g++ -std=c++20 -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -fno-exceptions -fno-rtti "
    "-fno-threadsafe-statics -ffunction-sections -fdata-sections --specs=nano.specs --specs=rdimon.specs";

struct FirmwareBuild {
  std::string name;         ///< e.g. "O2_contract_off"
  std::string optimisation; ///< "-O2" | "-Os"
  std::string contraction;  ///< "off" | "fast" (-ffp-contract)
  std::filesystem::path elf;
};

/// The four variants the main build makes (firmware/CMakeLists.txt), in the build tree's
/// firmware/target folder; their ELFs exist only when the cross tools were found.
std::vector<FirmwareBuild> DefaultBuilds();
/// The planted-fault ELF (-DTRICERT_PLANT_FAULT=1), for the tests.
std::filesystem::path FaultElf();
/// qemu-system-arm and arm-none-eabi-size/-nm as found at configure time ("" = not found).
std::filesystem::path DefaultQemu();
std::filesystem::path DefaultSizeTool();
std::filesystem::path DefaultNmTool();

struct FirmwareCheckOptions {
  std::filesystem::path qemu = DefaultQemu();
  std::filesystem::path size_tool = DefaultSizeTool();
  std::filesystem::path nm_tool = DefaultNmTool();
  std::vector<FirmwareBuild> builds = DefaultBuilds();
  /// Wall time one emulator run may take [s] before it is killed and reported.
  double timeout_s{120.0};
  /// Envelope inputs per controller (numerics.h SampleEnvelope), in [0, 100000].
  int envelope_inputs{300};
  std::uint64_t envelope_seed{1};
  /// Calls of the step per timed record, in [1, 4096]: the tick resolution (one SysTick tick
  /// = 40 instructions at QEMU's 25 MHz mps2 clock) divided by it.
  std::uint32_t repeat{8};
  double cpu_hz{216e6};              ///< the STM32F765's clock [Hz], for the CPU share
  std::optional<double> rate_hz;     ///< controller rate [Hz]; default 1 / sample_period_s
  /// -ffp-contract=off builds: the outputs newlib's libm computes directly (atan2f, asinf
  /// of the attitude command) and the largest difference [ulps] each may show against glibc
  /// (doc 05). Every other output may differ only in a record where one of these differs
  /// (the libm difference propagated, often to many ulps after a cancellation); a difference
  /// in a record whose libm outputs agree is unexplained and fails.
  std::vector<std::pair<std::string, std::uint64_t>> libm_ulps{{"phi_d", 1}, {"theta_d", 1}};
};

/// One output's comparison over a run's records.
struct OutputDifference {
  std::string output;           ///< VisitOutput's name
  bool status_word{false};
  std::int64_t differing{0};    ///< records where the words differ (NaNs alike)
  std::uint64_t max_ulps{0};    ///< float outputs: the largest difference [ulps]
  std::int64_t worst_record{-1};
  std::uint32_t host_word{0}, target_word{0};  ///< at the worst record
};

/// One controller run on one build.
struct ControllerRun {
  std::string controller;
  std::int64_t records{0}, recorded{0}, envelope{0};
  int exit_code{-1};
  bool timed_out{false};
  std::string failure;          ///< empty when the run and its files were sound
  double wall_s{0};
  std::vector<OutputDifference> differences;  ///< only outputs that differ
  /// Records with a difference while every libm output (FirmwareCheckOptions::libm_ulps)
  /// agrees bit for bit, and the first of them.
  std::int64_t unexplained_records{0}, first_unexplained{-1};
  double instructions_mean{0}, instructions_max{0}, instructions_min{0};
  double instructions_per_tick{0};
  double resolution_instructions{0};  ///< one tick / repeat
  double overhead_instructions{0};    ///< the empty step's, subtracted
  std::uint32_t step_allocations{0};
  std::uint32_t step_stack_bytes{0};  ///< measured by painting
  std::uint32_t heap_bytes{0};
  bool bit_exact() const { return failure.empty() && differences.empty(); }
};

struct BuildResult {
  FirmwareBuild build;
  verify::Verdict verdict{verify::Verdict::kNotRun};
  std::string reason;                 ///< why not run / what failed
  std::vector<ControllerRun> runs;
  std::uint64_t text{0}, data{0}, bss{0};   ///< arm-none-eabi-size [bytes]
  std::uint64_t step_code_bytes{0};   ///< tricert:: functions and data in the ELF (nm sizes)
  std::uint64_t stack_su_max{0};      ///< largest -fstack-usage frame of a tricert:: function
  std::string stack_su_function;
};

struct FirmwareCheckResult {
  std::string scenario;
  verify::Verdict verdict{verify::Verdict::kNotRun};
  std::vector<BuildResult> builds;
  double rate_hz{0}, cpu_hz{0};
  std::uint32_t repeat{1};
  std::vector<std::pair<std::string, std::uint64_t>> libm_ulps;
  double wall_s{0};
};

/// Records the inputs, writes DIR/<controller>/params.bin and inputs.bin, runs every build
/// and writes each run's outputs.bin, timing.bin and qemu.log under
/// DIR/<controller>/<build>/, then DIR/firmware_check.json and firmware_check.md (all
/// atomically). Throws ConfigError for bad options or a scenario the step cannot fly.
FirmwareCheckResult RunFirmwareCheck(const sim::Scenario& scenario, const FirmwareCheckOptions& options,
                                     const std::filesystem::path& dir);

/// The report (Markdown; what the console prints too).
std::string FirmwareCheckMarkdown(const FirmwareCheckResult& result);
std::string FirmwareCheckJson(const FirmwareCheckResult& result);

/// The exit status of `tricert firmware-check`: 0 pass, 1 fail, 4 not run (no build could
/// run: cross tools or ELFs missing), 3 inconclusive.
int FirmwareCheckExitCode(verify::Verdict v) noexcept;
inline constexpr int kExitNotRun = 4;

/// The difference of two float32 words in ulps (their distance on the ordered line of
/// floats; +0 and -0 are 0 apart); 0 when both are NaN, UINT64_MAX when one is.
std::uint64_t UlpDistance(std::uint32_t a, std::uint32_t b) noexcept;

}  // namespace tricert::firmware
