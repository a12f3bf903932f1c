#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <thread>

namespace tricert {

int ThreadCount(int requested) {
  if (requested > 0) return std::min(requested, 64);
  const unsigned hw = std::thread::hardware_concurrency();  // 0 when unknown
  return hw == 0 ? 1 : static_cast<int>(std::min(hw, 64u));
}

void RunAll(const std::vector<std::function<void()>>& tasks, int threads) {
  ThreadPool pool(static_cast<int>(std::min(tasks.size(), static_cast<std::size_t>(std::max(threads, 1)))));
  pool.ForEach(tasks.size(), [&tasks](std::size_t k) { tasks[k](); });
}

ThreadPool::ThreadPool(int threads) {
  const int wanted = ThreadCount(threads);
  try {
    for (int i = 1; i < wanted; ++i) workers_.emplace_back([this] { Work(); });
  } catch (...) {  // no thread to be had (std::system_error): the ones there and the caller do the work
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

// Takes indices until none is left (lock held on entry and on return).
void ThreadPool::Drain(std::unique_lock<std::mutex>& lock) {
  while (next_ < n_) {
    const std::size_t k = next_++;
    if (failed_) continue;
    ++running_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*fn_)(k);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    --running_;
    if (error) {
      errors_[k] = error;
      failed_ = true;
    }
  }
  if (running_ == 0) done_.notify_all();
}

void ThreadPool::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  // Generation 0 is the pool's start, before any ForEach: a worker that gets the lock late
  // still sees the batches begun since.
  std::uint64_t seen = 0;
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    Drain(lock);
  }
}

void ThreadPool::ForEach(std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (n == 0) return;
  if (workers_.empty() || n == 1) {  // on the calling thread, RunAll's rules
    std::exception_ptr first;
    for (std::size_t k = 0; k < n && !first; ++k) {
      try {
        fn(k);
      } catch (...) {
        first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  fn_ = &fn;
  n_ = n;
  next_ = 0;
  running_ = 0;
  failed_ = false;
  errors_.assign(n, nullptr);
  ++generation_;
  wake_.notify_all();
  Drain(lock);
  done_.wait(lock, [&] { return next_ >= n_ && running_ == 0; });
  fn_ = nullptr;
  n_ = 0;
  std::vector<std::exception_ptr> errors;
  errors.swap(errors_);
  lock.unlock();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace tricert
