// The Cortex-M7 harness (doc 05, issue 13): runs FlightStep<float> as the firmware
// compiles it on input records read from host files through semihosting, writes the raw
// output words and the instructions each step took. Run by firmware/firmware_check.cc:
//
//   qemu-system-arm -M mps2-an500 -cpu cortex-m7 -icount shift=0 -semihosting-config
//     enable=on,target=native,arg=harness,arg=PARAMS,arg=INPUTS,arg=OUTPUTS,arg=TIMING[,arg=REPEAT]
//
// (wire.h: the file formats and the exit statuses). The step runs on records read in
// batches into static buffers: no file I/O, allocation or stack painting inside the timed
// region, and the step itself allocates nothing (counted through --wrap=malloc).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/flight_step.h"
#include "firmware/target/semihosting.h"
#include "firmware/target/wire.h"

namespace fw = tricert::firmware;

// ---- allocation count (linked with --wrap=malloc and friends) ----------------------------
namespace {
volatile bool g_in_step = false;
volatile std::uint32_t g_step_allocations = 0;
void CountAllocation() {
  if (g_in_step) g_step_allocations = g_step_allocations + 1;
}
}  // namespace
extern "C" {
struct _reent;
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __real__malloc_r(_reent*, std::size_t);
void* __real__calloc_r(_reent*, std::size_t, std::size_t);
void* __real__realloc_r(_reent*, void*, std::size_t);
void* __wrap_malloc(std::size_t n) { CountAllocation(); return __real_malloc(n); }
void* __wrap_calloc(std::size_t a, std::size_t b) { CountAllocation(); return __real_calloc(a, b); }
void* __wrap_realloc(void* p, std::size_t n) { CountAllocation(); return __real_realloc(p, n); }
void* __wrap__malloc_r(_reent* r, std::size_t n) { CountAllocation(); return __real__malloc_r(r, n); }
void* __wrap__calloc_r(_reent* r, std::size_t a, std::size_t b) { CountAllocation(); return __real__calloc_r(r, a, b); }
void* __wrap__realloc_r(_reent* r, void* p, std::size_t n) { CountAllocation(); return __real__realloc_r(r, p, n); }
void* sbrk(std::ptrdiff_t);
extern char end[];  // mps2_an500.ld: where the heap starts
}

namespace {

// ---- SysTick (ARMv7-M ARM B3.3): a 24-bit down-counter on the processor clock -------------
volatile std::uint32_t& Reg(std::uint32_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }
constexpr std::uint32_t kSystCsr = 0xE000E010, kSystRvr = 0xE000E014, kSystCvr = 0xE000E018;
constexpr std::uint32_t kTickMask = 0x00FFFFFFu;
void StartSysTick() {
  Reg(kSystRvr) = kTickMask;
  Reg(kSystCvr) = 0;          // any write clears the count
  Reg(kSystCsr) = 1u | 4u;    // enable, processor clock, no interrupt
}
inline std::uint32_t Ticks() { return Reg(kSystCvr); }
/// Ticks from `start` to `end` of the down-counter (one wrap at most: 2^24 ticks).
inline std::uint32_t Elapsed(std::uint32_t start, std::uint32_t end) { return (start - end) & kTickMask; }

/// Ticks of n iterations of a two-instruction loop (subs, bne): 2n instructions.
__attribute__((noipa)) std::uint32_t CalibrationTicks(std::uint32_t n) {
  const std::uint32_t t0 = Ticks();
  asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
  return Elapsed(t0, Ticks());
}

using StepFn = void (*)(const fw::FlightStep<float>&, const fw::StepInput<float>&, fw::StepOutput<float>*);
__attribute__((noipa)) void RealStep(const fw::FlightStep<float>& step, const fw::StepInput<float>& in,
                                     fw::StepOutput<float>* out) {
#if defined(TRICERT_PLANT_FAULT) && TRICERT_PLANT_FAULT == 1
  asm volatile("udf #0");  // the planted fault: an undefined instruction (UsageFault)
#elif defined(TRICERT_PLANT_FAULT) && TRICERT_PLANT_FAULT == 2
  *reinterpret_cast<volatile std::uint32_t*>(0xF0000000u) = 0;  // a store where nothing is mapped
#endif
  *out = step(in);
}
__attribute__((noipa)) void EmptyStep(const fw::FlightStep<float>&, const fw::StepInput<float>&,
                                      fw::StepOutput<float>*) {}

/// Ticks of `repeat` calls of fn: the same sequence for the step and for the empty step,
/// so the difference is the step's own.
__attribute__((noipa)) std::uint32_t TimeCalls(StepFn fn, const fw::FlightStep<float>& step,
                                               const fw::StepInput<float>& in, fw::StepOutput<float>* out,
                                               std::uint32_t repeat) {
  const std::uint32_t t0 = Ticks();
  for (std::uint32_t r = 0; r < repeat; ++r) fn(step, in, out);
  return Elapsed(t0, Ticks());
}

// ---- stack painting -----------------------------------------------------------------------
constexpr std::uint32_t kPaint = 0xC5A5C5A5u;
constexpr std::uint32_t kPaintWords = 4096;  // 16 KiB below the painter's frame
__attribute__((noipa)) std::uint32_t* Paint() {
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  std::uint32_t* top = reinterpret_cast<std::uint32_t*>(sp - 64);  // below this frame
  for (std::uint32_t i = 1; i <= kPaintWords; ++i) *(top - i) = kPaint;
  return top;
}
/// Bytes below `top` that were written since Paint (the deepest word not the pattern).
std::uint32_t PaintedDepth(const std::uint32_t* top) {
  std::uint32_t i = kPaintWords;
  while (i > 0 && *(top - i) == kPaint) --i;
  return i * 4u;
}

// ---- records -------------------------------------------------------------------------------
constexpr std::uint32_t kBatch = 256;
std::uint32_t g_in_words[kBatch][fw::kInputWords];
std::uint32_t g_out_words[kBatch][fw::kOutputWords];
std::uint32_t g_ticks[kBatch];
fw::FlightParams g_params;

void FromWords(const std::uint32_t* w, fw::StepInput<float>* in) {
  int k = 0;
  fw::VisitInput(*in, [&](const char*, float& x) { std::memcpy(&x, &w[k++], 4); });
}
void ToWords(fw::StepOutput<float>& out, std::uint32_t* w) {
  int k = 0;
  fw::VisitOutput(out, [&](const char*, float& x) { std::memcpy(&w[k++], &x, 4); },
                  [&](const char*, std::uint32_t& x) { w[k++] = x; });
}

/// Runs and times one batch; returns the stack depth the steps used below the caller.
__attribute__((noipa)) std::uint32_t RunBatch(const fw::FlightStep<float>& step, std::uint32_t n,
                                              std::uint32_t repeat) {
  std::uint32_t* top = Paint();
  for (std::uint32_t i = 0; i < n; ++i) {
    fw::StepInput<float> in;
    FromWords(g_in_words[i], &in);
    fw::StepOutput<float> out;
    g_in_step = true;
    g_ticks[i] = TimeCalls(RealStep, step, in, &out, repeat);
    g_in_step = false;
    ToWords(out, g_out_words[i]);
  }
  return PaintedDepth(top);
}

int Fail(int code, const char* what, const char* name) {
  std::fprintf(stderr, "harness: %s: %s\n", what, name);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "harness: usage: harness PARAMS INPUTS OUTPUTS TIMING [REPEAT]\n");
    return fw::kHarnessUsage;
  }
  std::uint32_t repeat = 1;
  if (argc == 6) {
    repeat = static_cast<std::uint32_t>(std::strtoul(argv[5], nullptr, 10));
    if (repeat < 1 || repeat > 4096) return Fail(fw::kHarnessUsage, "REPEAT not in [1, 4096]", argv[5]);
  }
  // The parameters: magic, layout word, the struct's bytes, nothing more.
  std::FILE* pf = std::fopen(argv[1], "rb");
  if (pf == nullptr) return Fail(fw::kHarnessIo, "cannot open", argv[1]);
  std::uint32_t head[2] = {0, 0};
  const bool whole = std::fread(head, 4, 2, pf) == 2 && std::fread(&g_params, sizeof g_params, 1, pf) == 1;
  char extra = 0;
  const bool trailing = std::fread(&extra, 1, 1, pf) == 1;
  std::fclose(pf);
  if (!whole || trailing) return Fail(fw::kHarnessBadParams, "parameter file size differs from FlightParams", argv[1]);
  if (head[0] != fw::kParamsMagic) return Fail(fw::kHarnessBadParams, "parameter magic differs", argv[1]);
  if (head[1] != fw::LayoutWord()) {
    std::fprintf(stderr, "harness: layout word 0x%08lx of %s differs from the firmware's 0x%08lx\n",
                 static_cast<unsigned long>(head[1]), argv[1], static_cast<unsigned long>(fw::LayoutWord()));
    return fw::kHarnessBadParams;
  }
  const fw::FlightStep<float> step(g_params);

  std::FILE* in = std::fopen(argv[2], "rb");
  if (in == nullptr) return Fail(fw::kHarnessIo, "cannot open", argv[2]);
  std::FILE* out = std::fopen(argv[3], "wb");
  if (out == nullptr) return Fail(fw::kHarnessIo, "cannot create", argv[3]);
  std::FILE* tf = std::fopen(argv[4], "wb");
  if (tf == nullptr) return Fail(fw::kHarnessIo, "cannot create", argv[4]);

  StartSysTick();
  fw::TimingHeader h;
  h.repeat = repeat;
  h.calibration_instructions = 2u * 200000u;
  h.calibration_ticks = CalibrationTicks(200000u);
  {
    const fw::StepInput<float> zero{};
    fw::StepOutput<float> sink{};
    h.empty_trials = 256;
    for (std::uint32_t t = 0; t < h.empty_trials; ++t) h.empty_ticks_sum += TimeCalls(EmptyStep, step, zero, &sink, repeat);
  }
  // The header is rewritten at the end; its place is taken now.
  if (std::fwrite(&h, sizeof h, 1, tf) != 1) return Fail(fw::kHarnessIo, "cannot write", argv[4]);
  for (;;) {
    const std::size_t got = std::fread(g_in_words, 4, kBatch * fw::kInputWords, in);
    if (got % fw::kInputWords != 0) return Fail(fw::kHarnessBadInputs, "input file is not whole records", argv[2]);
    const auto n = static_cast<std::uint32_t>(got / fw::kInputWords);
    if (n == 0) break;
    const std::uint32_t depth = RunBatch(step, n, repeat);
    if (depth > h.step_stack_bytes) h.step_stack_bytes = depth;
    h.records += n;
    if (std::fwrite(g_out_words, 4, n * fw::kOutputWords, out) != n * fw::kOutputWords ||
        std::fwrite(g_ticks, 4, n, tf) != n) {
      return Fail(fw::kHarnessIo, "cannot write", argv[3]);
    }
    if (n < kBatch) break;
  }
  std::fclose(in);
  h.step_allocations = g_step_allocations;
  h.heap_bytes = static_cast<std::uint32_t>(static_cast<char*>(sbrk(0)) - end);
  if (std::fclose(out) != 0) return Fail(fw::kHarnessIo, "cannot close", argv[3]);
  if (std::fseek(tf, 0, SEEK_SET) != 0 || std::fwrite(&h, sizeof h, 1, tf) != 1 || std::fclose(tf) != 0) {
    return Fail(fw::kHarnessIo, "cannot write", argv[4]);
  }
  return fw::kHarnessOk;
}
