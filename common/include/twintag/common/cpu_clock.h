#pragma once
// CPU time of the calling thread, for per-step cost figures that the other
// threads and processes of a busy machine do not inflate.

#include <ctime>

namespace twintag {

inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace twintag
