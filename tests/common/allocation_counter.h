#pragma once
/// @file
/// Counts heap allocations by replacing the global operator new (doc 00: the controller
/// step and the plant's right-hand side allocate nothing). Include it in exactly ONE
/// translation unit of a test program: it defines the replacement operators.

#include <atomic>
#include <cstdlib>
#include <new>

namespace tricert::testing {
/// Allocations through the global operator new so far in this program.
inline std::atomic<long> g_allocations{0};
inline long AllocationCount() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace tricert::testing

void* operator new(std::size_t n) {
  tricert::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
