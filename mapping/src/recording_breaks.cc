#include "recording_breaks.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace twintag::mapping {

std::string RecordingBreakOptions::Check() const {
  if (!(score_ratio > 0.0 && score_ratio < 1.0)) return "breaks.score_ratio must be in (0, 1)";
  if (history_scans < 2) return "breaks.history_scans must be >= 2";
  if (!(rescue_linear_window_m >= 0.0) || !(rescue_angular_window_rad >= 0.0) || !(rescue_min_gain >= 0.0))
    return "breaks.rescue windows must be >= 0";
  if (confirm_scans < 1) return "breaks.confirm_scans must be >= 1";
  if (!(confirm_travel_m > 0.0) || !(confirm_turn_rad > 0.0) || !(confirm_seconds > 0.0))
    return "breaks.confirm_travel, confirm_turn and confirm_seconds must be > 0";
  if (!(gap_seconds > 0.0) || !(gap_min_travel_m >= 0.0) || !(gap_min_turn_rad >= 0.0))
    return "breaks.gap_seconds must be > 0, gap_min_travel and gap_min_turn >= 0";
  return "";
}

bool BreakDetector::Ready() const {
  return options_.enabled && static_cast<int>(history_.size()) * 2 >= options_.history_scans;
}

double BreakDetector::Median() const {
  std::vector<double> sorted(history_.begin(), history_.end());
  if (sorted.empty()) return 0.0;
  const auto middle = sorted.begin() + static_cast<long>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle;
}

bool BreakDetector::IsSuspect(double score) const {
  return Ready() && score < options_.score_ratio * Median();
}

bool BreakDetector::RunFollowsCrossedGap() const {
  return suspect_run_ > 0 && run_after_gap_ &&
         (gap_travel_m_ >= options_.gap_min_travel_m || gap_turn_rad_ >= options_.gap_min_turn_rad);
}

void BreakDetector::SeeScan(double t) {
  previous_t_ = last_t_;
  last_t_ = t;
}

void BreakDetector::Accept(double score) {
  history_.push_back(score);
  if (static_cast<int>(history_.size()) > options_.history_scans) history_.pop_front();
  suspect_run_ = 0;
}

bool BreakDetector::AddSuspect(double t, const Pose2& odom_delta) {
  const double step_travel = std::hypot(odom_delta.x, odom_delta.y), step_turn = std::abs(odom_delta.yaw);
  if (suspect_run_++ == 0) {
    run_start_t_ = t;
    run_travel_m_ = run_turn_rad_ = 0.0;
    run_after_gap_ = t - previous_t_ >= options_.gap_seconds;
    gap_travel_m_ = step_travel;
    gap_turn_rad_ = step_turn;
  } else {
    run_travel_m_ += step_travel;
    run_turn_rad_ += step_turn;
    if (suspect_run_ == 2) {
      gap_travel_m_ += step_travel;
      gap_turn_rad_ += step_turn;
    }
  }
  return suspect_run_ >= options_.confirm_scans &&
         (run_travel_m_ >= options_.confirm_travel_m || run_turn_rad_ >= options_.confirm_turn_rad ||
          t - run_start_t_ >= options_.confirm_seconds);
}

int BreakDetector::SuspectRun() const { return suspect_run_; }

void BreakDetector::Reset() {
  history_.clear();
  suspect_run_ = 0;
}

}  // namespace twintag::mapping
