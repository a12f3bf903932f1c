#pragma once
/// @file
/// The files the Cortex-M7 harness reads and writes, shared by the harness and the host
/// (firmware/firmware_check.cc): little-endian 32-bit words throughout.
///
/// - parameters: kParamsMagic, LayoutWord(), then the bytes of FlightParams as they are;
/// - inputs: records of kInputWords words, each a StepInput<float> in VisitInput order;
/// - outputs: records of kOutputWords words, each a StepOutput<float> in VisitOutput order;
/// - timing: kTimingHeaderWords words (TimingHeader), then one word per record: the SysTick
///   ticks that `repeat` calls of the step took (see TimingHeader).

#include <cstdint>

#include "firmware/flight_step.h"

namespace tricert::firmware {

inline constexpr std::uint32_t kParamsMagic = 0x50464354u;  ///< "TCFP"
inline constexpr std::uint32_t kTimingMagic = 0x4D544354u;  ///< "TCTM"
inline constexpr std::uint32_t kTimingVersion = 1;

/// Words of one record: every field of StepInput<float> and StepOutput<float> is one
/// 32-bit word (float or std::uint32_t), so the size says how many the visitors visit
/// (tests/firmware checks the visitors agree).
inline constexpr int kInputWords = static_cast<int>(sizeof(StepInput<float>) / 4);
inline constexpr int kOutputWords = static_cast<int>(sizeof(StepOutput<float>) / 4);
static_assert(kInputWords == 40 && kOutputWords == 44, "flight_step.h changed: update the wire format's users");

/// The timing file's header. Instructions of one step (QEMU -icount shift=0: one
/// instruction per ns of virtual time; SysTick on the processor clock):
///   instructions per tick  = calibration_instructions / calibration_ticks
///   instructions per step  = (record_ticks - empty_ticks_sum / empty_trials)
///                            x instructions per tick / repeat
/// where the empty trials time the same call sequence with a step that does nothing (the
/// harness's own overhead: the SysTick reads, the loop, the indirect call).
struct TimingHeader {
  std::uint32_t magic{kTimingMagic};
  std::uint32_t version{kTimingVersion};
  std::uint32_t records{0};
  std::uint32_t repeat{1};                    ///< calls of the step per timed record
  std::uint32_t empty_trials{0};
  std::uint32_t empty_ticks_sum{0};
  std::uint32_t calibration_instructions{0};  ///< of a subs/bne loop
  std::uint32_t calibration_ticks{0};
  std::uint32_t step_allocations{0};          ///< malloc/calloc/realloc calls inside the step (must be 0)
  std::uint32_t step_stack_bytes{0};          ///< stack the step used, measured by painting
  std::uint32_t heap_bytes{0};                ///< what the heap grew to by the end (newlib-nano stdio)
};
inline constexpr int kTimingHeaderWords = static_cast<int>(sizeof(TimingHeader) / 4);

/// Exit statuses of the harness (faults are 100 + the exception number, startup.cc).
enum HarnessExit : int {
  kHarnessOk = 0,
  kHarnessUsage = 2,         ///< wrong argument count or repeat
  kHarnessIo = 3,            ///< a file did not open, read or write
  kHarnessBadParams = 4,     ///< magic, layout word or size of the parameters differ
  kHarnessBadInputs = 5,     ///< the input file is not whole records
};

}  // namespace tricert::firmware
