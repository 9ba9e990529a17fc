#include "work_pool.h"

#include "twintag/common/errors.h"

namespace twintag::rosbag_io {

WorkPool::WorkPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  capacity_ = static_cast<size_t>(2 * threads);
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this] { Run(); });
}

WorkPool::~WorkPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  work_ready_.notify_all();
  space_ready_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkPool::Submit(Task task) {
  std::unique_lock<std::mutex> lock(mutex_);
  space_ready_.wait(lock, [&] { return queue_.size() < capacity_ || stopping_; });
  if (!first_error_.message.empty()) return;  // Finish() reports it; no point in more work.
  queue_.push_back(std::move(task));
  work_ready_.notify_one();
}

bool WorkPool::failed() {
  std::lock_guard<std::mutex> lock(mutex_);
  return !first_error_.message.empty();
}

void WorkPool::Finish(const std::string& input_file) {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return queue_.empty() && running_ == 0; });
  if (first_error_.message.empty()) return;
  if (first_error_.bad_input) throw InputError({input_file, 0, ""}, first_error_.message);
  throw JobError(first_error_.message);
}

void WorkPool::Run() {
  for (;;) {
    Task task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (stopping_) return;
      task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    space_ready_.notify_one();
    Failure error;
    try {
      error = task();
    } catch (const std::exception& e) {
      error = {false, e.what()};
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
      if (!error.message.empty() && first_error_.message.empty()) first_error_ = error;
    }
    idle_.notify_all();
  }
}

}  // namespace twintag::rosbag_io
