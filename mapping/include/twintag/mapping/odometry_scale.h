#pragma once
// The odometry's distance scale learnt from scans: the ratio of the distance
// the scans say the robot drove to the distance its odometry says, over the
// stretches where the scans fixed the motion. The map builder and the
// localizer both learn it and scale every odometry increment by it.

#include <Eigen/Core>
#include <string>

#include "twintag/common/pose2.h"

namespace twintag::mapping {

// The wheel odometry's distance scale, learnt from the scans that fixed
// their own motion and used for the prediction of every scan: a wheel radius
// 1% off (the simulator's default, and common on real robots) stretches
// whatever the laser cannot see, the length of a featureless corridor, by as
// much. The estimate is sum(matched . odometry) / sum(odometry . odometry)
// over segments of travel through scans that all fixed their motion, each
// weighted down by the travel since it.
struct OdometryScaleOptions {
  bool enabled = true;
  double segment_m = 1.0;             // Odometry travel per segment.
  double max_segment_mismatch = 0.2;  // A segment scans and odometry disagree on by more is left out.
  double min_travel_m = 5.0;          // Calibrated travel before the estimate is used.
  double memory_m = 300.0;      // Segments fade over this much travel after them (a wheel wears slowly).
  double max_correction = 0.1;  // The scale stays within 1 +- this.

  std::string Check() const;
};

// An odometry increment with its translation scaled (the rotation is the
// gyro's or the wheels' difference, not a distance).
inline Pose2 ScaleTranslation(const Pose2& odom_delta, double scale) {
  return Pose2(scale * odom_delta.x, scale * odom_delta.y, odom_delta.yaw);
}

// The odometry's random-walk noise once scaled, from the same segments: each
// a standard deviation over one unit of motion (variances grow linearly with
// it). What the localizer needs to grow an estimate carried by the odometry
// as the odometry really drifts, rather than as nav2's generic alphas say.
struct OdometryNoise {
  double along_per_sqrt_m = 0.0;    // Distance error along the travel.
  double lateral_per_sqrt_m = 0.0;  // Sideways (a heading error, a wheel's slip).
  double yaw_per_sqrt_m = 0.0;      // Heading error per metre driven...
  double yaw_per_sqrt_rad = 0.0;    // ...and per radian turned.
  int segments = 0;                 // How many segments it was fitted on.

  bool known() const { return along_per_sqrt_m > 0.0; }
};

class OdometryScale {
 public:
  explicit OdometryScale(const OdometryScaleOptions& options) : options_(options) {}

  // Every scan in order: the odometry since the previous scan, the scan's
  // pose, and whether it fixed its motion. A run of scans that fixed theirs
  // makes one segment per segment_m of travel: per step, the odometry's own
  // noise would bias the ratio low (by its variance over the step's square).
  void AddScan(const Pose2& odom_delta, const Pose2& local_from_base, bool fixed);
  // A scale known before (the commissioning drive's), worth `travel_m` of
  // segments: it is used at once and new segments move it only as they add up.
  void SetPrior(double scale, double travel_m);
  // A new piece of trajectory: no segment spans the break.
  void Break() { anchored_ = false; }

  // 1 until min_travel_m is calibrated (or when disabled).
  double scale() const;
  // The odometry's increment with its translation scaled.
  Pose2 Correct(const Pose2& odom_delta) const;
  // Whether a segment is under way (its first scan fixed its motion).
  bool anchored() const { return anchored_; }
  double calibrated_travel_m() const { return travel_m_; }
  // The noise about scale() over every segment (not faded: the noise is the
  // wheels' and the floor's, not a wear); unknown below kMinNoiseSegments.
  OdometryNoise noise() const;
  static constexpr int kMinNoiseSegments = 10;

 private:
  void AddSegment(const Pose2& odom, const Pose2& matched);

  OdometryScaleOptions options_;
  bool anchored_ = false;  // The segment's first scan...
  Pose2 anchor_local_from_base_;
  Pose2 odometry_since_anchor_;                          // ...and the odometry since.
  double matched_dot_odom_ = 0.0, odom_dot_odom_ = 0.0;  // Faded sums.
  double travel_m_ = 0.0;
  double prior_m_ = 0.0;
  // Per segment i with odometry length b_i along unit u_i and matched motion
  // m_i: a_i = m_i . u_i, the unfaded sums that give sum (a_i - k b_i)^2 for
  // any k (sum b_i is travel_m_).
  double sum_aa_ = 0.0, sum_ab_ = 0.0, sum_bb_ = 0.0;
  double sum_lateral2_ = 0.0;
  // The heading residuals' squares r_i^2 regressed on length b_i (sum b_i^2 is
  // sum_bb_) and turn t_i.
  double yaw_bt_ = 0.0, yaw_tt_ = 0.0, yaw_rb_ = 0.0, yaw_rt_ = 0.0;
  int segments_ = 0;
};

}  // namespace twintag::mapping
