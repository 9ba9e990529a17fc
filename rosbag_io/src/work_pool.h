#pragma once
// A few worker threads for the slow, independent part of an import or export
// (encoding and writing images). Bounded, so a bag of raw images never sits in
// memory; the first error is kept and rethrown by Finish().

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace twintag::rosbag_io {

class WorkPool {
 public:
  // What a task found wrong: bad input (the bag's data) or a failed write.
  struct Failure {
    bool bad_input = false;
    std::string message;  // Empty: the task succeeded.
  };
  using Task = std::function<Failure()>;

  explicit WorkPool(int threads);  // <= 0: all cores.
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  // Blocks while the queue is full.
  void Submit(Task task);
  // Waits for every task; throws the first failure: InputError naming
  // `input_file`, or JobError.
  void Finish(const std::string& input_file);
  bool failed();

 private:
  void Run();

  std::mutex mutex_;
  std::condition_variable work_ready_, space_ready_, idle_;
  std::deque<Task> queue_;
  size_t capacity_;
  int running_ = 0;
  bool stopping_ = false;
  Failure first_error_;
  std::vector<std::thread> threads_;
};

}  // namespace twintag::rosbag_io
