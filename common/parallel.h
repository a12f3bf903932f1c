#pragma once
/// @file
/// Independent host-side tasks on a few threads (issue 10: the checks beside a flight, the
/// integration budget's reruns, run at once when cores are free). Host only: the controller
/// step never sees a thread.

#include <functional>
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

}  // namespace tricert
