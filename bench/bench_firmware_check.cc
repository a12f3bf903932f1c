// tricert firmware-check end to end on paper_case1 (doc 05, issue 13): wall time of the
// whole check (recording the inputs, the host float32 emulation, the QEMU runs of the
// -O2 and -Os contraction-off builds, the comparison), and as counters what the firmware
// costs: instructions per controller step (BLF gain set IAOBS and the PID; QEMU -icount
// exact count, the harness's overhead subtracted), flash and RAM (arm-none-eabi-size).
// Reports, never asserts.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "firmware/firmware_check.h"
#include "sim/scenario.h"

namespace fw = tricert::firmware;

static void BM_FirmwareCheckPaperCase1(benchmark::State& state) {
  const auto s = tricert::sim::LoadScenario(TRICERT_SOURCE_DIR "/scenarios/paper_case1.toml");
  fw::FirmwareCheckOptions o;
  std::erase_if(o.builds, [](const fw::FirmwareBuild& b) { return b.contraction != "off"; });
  if (o.qemu.empty() || o.builds.empty() || !std::filesystem::exists(o.builds[0].elf)) {
    state.SkipWithError("firmware: the cross tools were not found at configure time");
    return;
  }
  const auto dir = std::filesystem::temp_directory_path() / ("tricert_bench_fw_" + std::to_string(getpid()));
  fw::FirmwareCheckResult r;
  for (auto _ : state) {
    r = fw::RunFirmwareCheck(s, o, dir);
    benchmark::DoNotOptimize(r.verdict);
  }
  for (const auto& b : r.builds) {
    const std::string opt = b.build.optimisation.substr(1);  // "O2" | "Os"
    for (const auto& run : b.runs) {
      const std::string who = run.controller == "PID" ? "PID" : run.controller;
      if (who != "PID" && who != "IAOBS") continue;
      state.counters["instr_" + who + "_" + opt] = run.instructions_mean;
      state.counters["instr_max_" + who + "_" + opt] = run.instructions_max;
    }
    state.counters["flash_B_" + opt] = static_cast<double>(b.text + b.data);
    state.counters["ram_B_" + opt] = static_cast<double>(b.data + b.bss);
  }
  state.counters["pass"] = r.verdict == tricert::verify::Verdict::kPass ? 1 : 0;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_FirmwareCheckPaperCase1)->Unit(benchmark::kSecond)->Iterations(3);

BENCHMARK_MAIN();
