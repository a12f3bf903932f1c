// common/parallel.h: RunAll and the persistent ThreadPool (issue 15: the optimisers'
// batches). Every index runs exactly once, the first exception in index order is the one
// rethrown, the pool is reusable across batches, and one thread means the caller's alone.

#include "common/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <stdexcept>
#include <thread>
#include <vector>

namespace tricert {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceOverManyBatches) {
  ThreadPool pool(2);
  EXPECT_EQ(pool.threads(), 2);
  for (int batch = 0; batch < 200; ++batch) {
    const std::size_t n = 1 + static_cast<std::size_t>(batch % 37);
    std::vector<std::atomic<int>> hits(n);
    pool.ForEach(n, [&](std::size_t k) { hits[k].fetch_add(1); });
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(hits[k].load(), 1) << "batch " << batch << " index " << k;
  }
  pool.ForEach(0, [](std::size_t) { FAIL() << "no index in an empty range"; });
}

TEST(ThreadPool, UsesTheWorkersWhenGivenMoreThanOneThread) {
  ThreadPool pool(2);
  std::atomic<int> inside{0}, most{0};
  pool.ForEach(8, [&](std::size_t) {
    const int now = inside.fetch_add(1) + 1;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inside.fetch_sub(1);
  });
  EXPECT_EQ(most.load(), 2);  // both threads worked at once at some point (8 x 20 ms sleeps)
}

TEST(ThreadPool, OneThreadRunsOnTheCaller) {
  ThreadPool pool(1);
  const auto caller = std::this_thread::get_id();
  pool.ForEach(5, [&](std::size_t) { EXPECT_EQ(std::this_thread::get_id(), caller); });
}

TEST(ThreadPool, RethrowsTheFirstErrorInIndexOrderAndStaysUsable) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    try {
      pool.ForEach(50, [](std::size_t k) {
        if (k == 3 || k == 40) throw std::runtime_error("index " + std::to_string(k));
      });
      FAIL() << "expected a throw";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 3") << threads << " threads";
    }
    std::atomic<int> count{0};
    pool.ForEach(10, [&](std::size_t) { count.fetch_add(1); });
    EXPECT_EQ(count.load(), 10);
  }
}

TEST(RunAll, RunsEveryTaskAndRethrowsTheFirst) {
  std::vector<int> out(6, 0);
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 6; ++i) tasks.push_back([&out, i] { out[i] = i * i; });
  RunAll(tasks, 2);
  EXPECT_EQ(out, (std::vector<int>{0, 1, 4, 9, 16, 25}));
  tasks.push_back([] { throw std::logic_error("last"); });
  EXPECT_THROW(RunAll(tasks, 2), std::logic_error);
}

}  // namespace
}  // namespace tricert
