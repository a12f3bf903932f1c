#include "common/interrupt.h"

#include <signal.h>

namespace tricert {

namespace {

std::atomic<bool> g_interrupted{false};
volatile sig_atomic_t g_signal = 0;

extern "C" void OnSignal(int sig) {
  g_signal = sig;
  g_interrupted.store(true, std::memory_order_relaxed);
  ::signal(sig, SIG_DFL);  // a second signal kills
}

static_assert(std::atomic<bool>::is_always_lock_free, "the handler needs a lock-free flag");

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& InterruptFlag() noexcept { return g_interrupted; }

int InterruptSignal() noexcept { return g_signal; }

}  // namespace tricert
