#pragma once
/// @file
/// Independent host-side tasks on a few threads (issue 10: the checks beside a flight, the
/// integration budget's reruns, run at once when cores are free). Host only: the controller
/// step never sees a thread.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tricert {

/// The threads to use for `requested`: itself when > 0, else
/// std::thread::hardware_concurrency() (1 when unknown), at most 64.
int ThreadCount(int requested);

/// Runs every task on up to `threads` threads, the caller's among them, taking the tasks in
/// order (put the longest first). Once one throws, the tasks not yet started are skipped;
/// after every started task has ended, the first exception in task order is rethrown. With
/// threads <= 1 (or one task) everything runs on the calling thread, one after another. A
/// task must write only what it alone owns; then the results do not depend on `threads`.
void RunAll(const std::vector<std::function<void()>>& tasks, int threads);

/// A fixed set of worker threads that run one index range at a time (the optimisers'
/// population batches, issue 15: thousands of batches, so the threads are made once).
/// ForEach has RunAll's rules: the indices are taken in order, the caller's thread works
/// too, once one call throws the indices not yet started are skipped, and the first
/// exception in index order is rethrown after every started call has ended.
class ThreadPool {
 public:
  /// `threads` as ThreadCount(threads): the caller plus threads - 1 workers.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// fn(0), ..., fn(n - 1), at once on the pool; returns when all have ended. Not reentrant.
  void ForEach(std::size_t n, const std::function<void(std::size_t)>& fn);

 private:
  void Work();
  void Drain(std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* fn_{nullptr};
  std::size_t n_{0}, next_{0}, running_{0};
  std::uint64_t generation_{0};
  bool failed_{false}, stop_{false};
  std::vector<std::exception_ptr> errors_;
};

}  // namespace tricert
