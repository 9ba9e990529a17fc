#pragma once
// Items [0, n) over a few threads, each with its own worker (a detector is
// not shared between threads). Results go into per-item slots, so they do not
// depend on the thread count.

#include <cstddef>
#include <functional>

namespace twintag {

// `make_worker` runs once per thread and returns what handles one item;
// threads 0 = all cores (never more threads than items). The first exception
// a worker throws stops the handing out of items and is rethrown here once
// every thread has stopped.
void ParallelFor(size_t n, int threads, const std::function<std::function<void(size_t)>()>& make_worker);

}  // namespace twintag
