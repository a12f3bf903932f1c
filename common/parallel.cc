#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace tricert {

int ThreadCount(int requested) {
  if (requested > 0) return std::min(requested, 64);
  const unsigned hw = std::thread::hardware_concurrency();  // 0 when unknown
  return hw == 0 ? 1 : static_cast<int>(std::min(hw, 64u));
}

void RunAll(const std::vector<std::function<void()>>& tasks, int threads) {
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < tasks.size();) {
      if (failed.load()) continue;
      try {
        tasks[k]();
      } catch (...) {
        errors[k] = std::current_exception();
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t wanted = std::min(tasks.size(), static_cast<std::size_t>(std::max(threads, 1)));
  try {
    for (std::size_t i = 1; i < wanted; ++i) pool.emplace_back(work);
  } catch (...) {  // no thread to be had (std::system_error): the ones there and the caller do the rest
  }
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace tricert
