// A small parallel loop for the libraries: results land in per-index slots, so the outcome does not
// depend on the number of threads.
#pragma once

#include <functional>
#include <string>

namespace mien {

// threads <= 0: all hardware threads.
int resolve_threads(int threads);

// Calls fn(i) for i in [0, n) on `threads` workers. The first exception thrown by fn is rethrown
// after every worker has stopped.
void parallel_for(int n, int threads, const std::function<void(int)>& fn);

// Reports progress of long work: the stage, items done and the total. May be called from any
// worker thread, but never concurrently (parallel_for_progress serialises it).
using ProgressFn = std::function<void(const std::string& stage, int done, int total)>;

// parallel_for that also passes the worker's number (0..threads-1, for per-worker state) and calls
// progress(stage, done, n) after each item.
void parallel_for_progress(int n, int threads, const std::string& stage, const ProgressFn& progress,
                           const std::function<void(int index, int worker)>& fn);

}  // namespace mien
