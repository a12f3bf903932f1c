#pragma once
/// @file
/// SIGINT and SIGTERM end a long command cleanly (issue 9): the handler only sets a flag;
/// the simulator polls it at every sample (sim::RunOptions::cancel) and stops, the command
/// then writes nothing half-done, removes its temporaries (common/output_folder.h) and exits
/// with 128 + the signal's number.

#include <atomic>

namespace tricert {

/// Installs the handlers (idempotent). After the first signal the flag is set; a second one
/// of the same kind gets the default action (kills the process).
void InstallInterruptHandlers();

/// The flag the handlers set (never cleared).
const std::atomic<bool>& InterruptFlag() noexcept;

/// The signal that set it (0 if none).
int InterruptSignal() noexcept;

}  // namespace tricert
