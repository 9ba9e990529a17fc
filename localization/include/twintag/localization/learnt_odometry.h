#pragma once
// The odometry as the localizer uses it, one of its parts: the distance
// scale (given, then learnt from the scans that fix the robot's motion,
// mapping::OdometryScale), the raw odometry scaled by it, and the noise the
// carried estimate grows by (given, learnt from the same segments once they
// give one, or unknown: nav2's alphas).

#include <optional>

#include "twintag/common/pose2.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/odometry_error_model.h"
#include "twintag/mapping/odometry_scale.h"

namespace twintag::localization {

class LearntOdometry {
 public:
  enum class NoiseSource { kAlphas, kGiven, kLearnt };

  explicit LearntOdometry(const MotionModelParams& params);

  // The raw odometry at a time at or after the last scan, scaled since it.
  Pose2 Scaled(const Pose2& raw_odom_from_base) const;
  // After each scan: the raw odometry at it, the estimate there (if any),
  // and whether the scan fixed the robot's motion from the last one in
  // every direction (only such steps teach the scale and the noise).
  void AddScan(const Pose2& raw_odom_from_base, const std::optional<Pose2>& estimate, bool fixed);

  // The scale in use: odometry_scale, moved by what the scans taught
  // (learn_odometry_scale), and the travel they taught it over.
  double scale() const { return params_.learn_odometry_scale ? learnt_.scale() : params_.odometry_scale; }
  double travel_m() const { return learnt_.calibrated_travel_m(); }
  // The scale's variance now: its prior's, less what the scans taught.
  double ScaleVariance() const;

  NoiseSource noise_source() const { return noise_source_; }
  // In use unless kAlphas.
  const OdometryErrorModel& error_model() const { return error_model_; }
  // kLearnt: the calibrated travel the noise was first learnt at.
  double noise_learnt_at_m() const { return noise_learnt_at_m_; }

 private:
  void UpdateLearntNoise();

  MotionModelParams params_;
  mapping::OdometryScale learnt_;
  NoiseSource noise_source_;
  OdometryErrorModel error_model_;
  int noise_segments_ = 0;  // Of the learnt noise in use.
  double noise_learnt_at_m_ = 0.0;
  bool have_scan_ = false;
  Pose2 raw_at_scan_, scaled_at_scan_;
};

}  // namespace twintag::localization
