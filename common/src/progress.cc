#include "twintag/common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace twintag {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)),
      total_(std::max(1L, total)),
      enabled_(enabled),
      terminal_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (!finished_ && enabled_ && terminal_ && last_percent_ >= 0) std::fputc('\n', stderr);
}

void Progress::Update(long done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const int percent = static_cast<int>(100 * std::min(done, total_) / total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (terminal_) {
    if (percent == last_percent_) return;
    const int width = 30;
    const int filled = percent * width / 100;
    std::fprintf(stderr, "\r%-12s [%.*s%*s] %3d%% %6.1fs", label_.c_str(), filled,
                 "##############################", width - filled, "", percent, elapsed);
    std::fflush(stderr);
  } else {
    if (std::chrono::duration<double>(now - last_print_).count() < 5.0 && percent < 100) return;
    if (percent == last_percent_) return;
    std::fprintf(stderr, "%s: %ld/%ld (%d%%) after %.1f s\n", label_.c_str(), done, total_, percent, elapsed);
    last_print_ = now;
  }
  last_percent_ = percent;
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  Update(total_);
  if (terminal_) std::fputc('\n', stderr);
  finished_ = true;
}

}  // namespace twintag
