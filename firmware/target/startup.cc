// The Cortex-M7 start-up of the harness (doc 05): the vector table, a Reset_Handler that
// turns the FPU on before any float instruction runs and then enters newlib's rdimon crt0
// (_start: .bss cleared, heap and stack from SYS_HEAPINFO, argv from SYS_GET_CMDLINE,
// constructors, main, exit), and fault handlers that end the emulator with a non-zero exit
// status instead of spinning (a hung run would only end at the host's timeout).
//
// Compiled without float code: nothing here may touch an FP register before CPACR is set
// (an FP instruction with the coprocessor off is a UsageFault, NOCP).

#include <cstdint>

#include "firmware/target/semihosting.h"

extern "C" {
void _start();          // newlib's crt0 (rdimon-crt0.o, from --specs=rdimon.specs)
extern char __stack[];  // mps2_an500.ld: the top of RAM
void Reset_Handler();
void NMI_Handler();
void HardFault_Handler();
void MemManage_Handler();
void BusFault_Handler();
void UsageFault_Handler();
void Default_Handler();
}

namespace {

using tricert::firmware::target::SemihostExit;
using tricert::firmware::target::SemihostPrint;

// System control block registers (ARMv7-M ARM B3.2).
volatile std::uint32_t& Reg(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }
constexpr std::uint32_t kCpacr = 0xE000ED88;  // coprocessor access control
constexpr std::uint32_t kShcsr = 0xE000ED24;  // system handler control and state
constexpr std::uint32_t kCfsr = 0xE000ED28;   // configurable fault status

/// The exit status of a fault: 100 + the exception number (HardFault 3 -> 103, MemManage
/// 104, BusFault 105, UsageFault 106, any other 100 + its number), so that a test tells a
/// fault from the harness's own error codes (1..9).
[[noreturn]] void Fault(const char* name, std::uint32_t exception_number) {
  SemihostPrint("firmware: fault: ");
  SemihostPrint(name);
  char hex[] = " CFSR=0x00000000\n";
  const std::uint32_t cfsr = Reg(kCfsr);
  for (int i = 0; i < 8; ++i) hex[8 + i] = "0123456789abcdef"[(cfsr >> (28 - 4 * i)) & 0xF];
  SemihostPrint(hex);
  SemihostExit(100 + exception_number);
}

}  // namespace

extern "C" void Reset_Handler() {
  // CP10 and CP11 full access (CPACR bits 20-23), then DSB/ISB so that the next
  // instruction sees the FPU on (ARMv7-M ARM B3.2.20).
  Reg(kCpacr) = Reg(kCpacr) | (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");
  // MemManage, BusFault and UsageFault as their own handlers (otherwise each escalates to
  // HardFault), so the exit status names the fault.
  Reg(kShcsr) = Reg(kShcsr) | (1u << 16) | (1u << 17) | (1u << 18);
  _start();
  SemihostExit(9);  // crt0 calls exit() and never returns
}

extern "C" void NMI_Handler() { Fault("NMI", 2); }
extern "C" void HardFault_Handler() { Fault("HardFault", 3); }
extern "C" void MemManage_Handler() { Fault("MemManage", 4); }
extern "C" void BusFault_Handler() { Fault("BusFault", 5); }
extern "C" void UsageFault_Handler() { Fault("UsageFault", 6); }
extern "C" void Default_Handler() {
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  Fault("unexpected exception", ipsr & 0x1FF);
}

/// The vector table (ARMv7-M ARM B1.5.3): the initial SP, then the handlers by exception
/// number; no peripheral interrupt is enabled, the first 16 external ones go to
/// Default_Handler in case one fires.
using Vector = void (*)();
extern "C" __attribute__((section(".vectors"), used)) const Vector kVectorTable[16 + 16] = {
    reinterpret_cast<Vector>(__stack),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 7-10 reserved
    Default_Handler,                                                    // SVCall
    Default_Handler, Default_Handler,                                   // debug monitor, reserved
    Default_Handler,                                                    // PendSV
    Default_Handler,                                                    // SysTick (its interrupt stays off)
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler,
};
