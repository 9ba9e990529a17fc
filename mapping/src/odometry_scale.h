#pragma once
// The odometry's distance scale learnt while mapping (OdometryScaleOptions,
// map_builder.h): the ratio of the distance the scans say the robot drove to
// the distance its odometry says, over the steps the scans fixed.

#include <Eigen/Core>

#include "twintag/common/pose2.h"
#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

class OdometryScale {
 public:
  explicit OdometryScale(const OdometryScaleOptions& options) : options_(options) {}

  // Every scan in order: the odometry since the previous scan, the scan's
  // pose, and whether it fixed its motion. A run of scans that fixed theirs
  // makes one segment per segment_m of travel: per step, the odometry's own
  // noise would bias the ratio low (by its variance over the step's square).
  void AddScan(const Pose2& odom_delta, const Pose2& local_from_base, bool fixed);
  // A new piece of trajectory: no segment spans the break.
  void Break() { anchored_ = false; }

  // 1 until min_travel_m is calibrated (or when disabled).
  double scale() const;
  // The odometry's increment with its translation scaled.
  Pose2 Correct(const Pose2& odom_delta) const;
  double calibrated_travel_m() const { return travel_m_; }

 private:
  void AddSegment(const Eigen::Vector2d& odom, const Eigen::Vector2d& matched);

  OdometryScaleOptions options_;
  bool anchored_ = false;  // The segment's first scan...
  Pose2 anchor_local_from_base_;
  Pose2 odometry_since_anchor_;  // ...and the odometry since.
  double matched_dot_odom_ = 0.0, odom_dot_odom_ = 0.0;  // Faded sums.
  double travel_m_ = 0.0;
};

}  // namespace twintag::mapping
