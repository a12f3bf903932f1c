#pragma once
/// @file
/// The two ARM semihosting calls the startup and the harness make themselves (the file I/O
/// goes through newlib's rdimon, which makes the same calls): on M-profile a semihosting
/// request is `bkpt 0xAB` with the operation in r0 and its argument in r1; QEMU
/// (-semihosting-config enable=on) services it and returns in r0.

#include <cstdint>

namespace tricert::firmware::target {

inline constexpr std::uint32_t kSysWrite0 = 0x04;        ///< print a NUL-terminated string
inline constexpr std::uint32_t kSysExitExtended = 0x20;  ///< end the emulator with a code
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

inline std::uint32_t Semihost(std::uint32_t op, const void* arg) noexcept {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/// Prints `text` on the emulator's console (QEMU's stderr/stdout, not a target file).
inline void SemihostPrint(const char* text) noexcept { Semihost(kSysWrite0, text); }

/// Ends the emulator with exit status `code` (SYS_EXIT_EXTENDED, ApplicationExit with a
/// subcode: QEMU exits with the subcode). Never returns.
[[noreturn]] inline void SemihostExit(std::uint32_t code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, code};
  for (;;) Semihost(kSysExitExtended, block);
}

}  // namespace tricert::firmware::target
