#pragma once
// Breaks in a recording, seen from the front end's match scores: a scan whose
// best fit to the local submaps scores far below the median of the scans
// matched before it is suspect; a run of suspect scans is a break (a robot
// carried or pushed while its wheels did not turn). Sudden, not gradual:
// entering new ground lowers the scores a little at a time.

#include <deque>

#include "twintag/mapping/map_builder_options.h"

namespace twintag::mapping {

class BreakDetector {
 public:
  explicit BreakDetector(const RecordingBreakOptions& options) : options_(options) {}

  // Enough matched scans seen to judge a score.
  bool Ready() const;
  bool IsSuspect(double score) const;
  // A matched scan: its score joins the history, and a run of suspects ends.
  void Accept(double score);
  // Every scan, first: the gap before a run is measured from the one before.
  void SeeScan(double t);
  // A suspect scan at time t, odom_delta from the scan before; true when it
  // makes the run a break (recording_breaks options).
  bool AddSuspect(double t, const Pose2& odom_delta);
  // The current run began at a gap in the recording that the odometry
  // crossed (RecordingBreakOptions::gap_seconds): not a kidnap.
  bool RunFollowsCrossedGap() const;
  // A new piece: nothing seen yet.
  void Reset();
  double Median() const;
  int SuspectRun() const;  // Suspect scans in the current run.

 private:
  const RecordingBreakOptions& options_;
  std::deque<double> history_;
  int suspect_run_ = 0;
  double run_start_t_ = 0.0, run_travel_m_ = 0.0, run_turn_rad_ = 0.0;
  double last_t_ = -1e300, previous_t_ = -1e300;  // This scan's time and the one before's.
  bool run_after_gap_ = false;
  double gap_travel_m_ = 0.0, gap_turn_rad_ = 0.0;  // The odometry over the gap and the scan after it.
};

}  // namespace twintag::mapping
