#pragma once
// The sweep's thread pool: a fixed number of threads taking items in increasing order, each item
// on one thread. Runs are coarse (seconds to hours), so a shared counter is all the scheduling
// needed, and taking items in grid order keeps the progress display and partial results in
// the order a person expects.

#include <cstddef>
#include <functional>

namespace ltldmp::experiments::runner {

// Calls fn(i) for every i in [0, count) on min(threads, count) threads (on the calling thread
// when that is 1). If fn throws, no further items are started, the running ones finish, and the
// first exception is rethrown.
void ParallelFor(size_t count, int threads, const std::function<void(size_t)>& fn);

}  // namespace ltldmp::experiments::runner
