#include "twintag/common/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace twintag {

void ParallelFor(size_t n, int threads, const std::function<std::function<void(size_t)>()>& make_worker) {
  if (n == 0) return;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int count =
      std::clamp(threads > 0 ? threads : hardware, 1, static_cast<int>(std::min<size_t>(n, 1 << 16)));
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto run = [&]() {
    try {
      const std::function<void(size_t)> work = make_worker();
      for (size_t i = next++; i < n; i = next++) work(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < count; ++k) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace twintag
