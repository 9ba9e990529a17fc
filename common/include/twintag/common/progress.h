#pragma once
// Progress of a long job on stderr: a redrawn bar on a terminal, plain lines
// every few seconds otherwise (CI logs, pipes).

#include <chrono>
#include <string>

namespace twintag {

class Progress {
 public:
  Progress(std::string label, long total, bool enabled = true);
  ~Progress();
  void Update(long done);
  void Finish();

 private:
  std::string label_;
  long total_;
  bool enabled_;
  bool terminal_;
  bool finished_ = false;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace twintag
