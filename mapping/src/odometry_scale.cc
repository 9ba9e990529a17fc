#include "twintag/mapping/odometry_scale.h"

#include <algorithm>
#include <cmath>

namespace twintag::mapping {

std::string OdometryScaleOptions::Check() const {
  if (!(segment_m > 0.0)) return "odometry_scale.segment must be > 0";
  if (!(max_segment_mismatch > 0.0 && max_segment_mismatch < 1.0))
    return "odometry_scale.max_segment_mismatch must be in (0, 1)";
  if (!(min_travel_m >= 0.0)) return "odometry_scale.min_travel must be >= 0";
  if (!(memory_m > 0.0)) return "odometry_scale.memory must be > 0";
  if (!(max_correction >= 0.0 && max_correction < 0.5))
    return "odometry_scale.max_correction must be in [0, 0.5)";
  return "";
}

void OdometryScale::AddScan(const Pose2& odom_delta, const Pose2& local_from_base, bool fixed) {
  if (!options_.enabled) return;
  if (!fixed) {
    anchored_ = false;
    return;
  }
  if (anchored_) {
    odometry_since_anchor_ = odometry_since_anchor_ * odom_delta;
    if (odometry_since_anchor_.translation().norm() < options_.segment_m) return;
    AddSegment(odometry_since_anchor_.translation(),
               (anchor_local_from_base_.inverse() * local_from_base).translation());
  }
  anchored_ = true;
  anchor_local_from_base_ = local_from_base;
  odometry_since_anchor_ = Pose2();
}

void OdometryScale::AddSegment(const Eigen::Vector2d& odom, const Eigen::Vector2d& matched) {
  const double odom_m = odom.norm();
  // Stale odometry, a wheel slipping: not the scale.
  if (std::abs(matched.norm() - odom_m) > options_.max_segment_mismatch * odom_m) return;
  const double fade = std::exp(-odom_m / options_.memory_m);
  matched_dot_odom_ = fade * matched_dot_odom_ + matched.dot(odom);
  odom_dot_odom_ = fade * odom_dot_odom_ + odom.squaredNorm();
  travel_m_ += odom_m;
}

void OdometryScale::SetPrior(double scale, double travel_m) {
  // As travel_m of segments of segment_m each, all at this scale.
  prior_m_ = travel_m;
  odom_dot_odom_ = travel_m * options_.segment_m;
  matched_dot_odom_ = scale * odom_dot_odom_;
}

double OdometryScale::scale() const {
  if (!options_.enabled || travel_m_ + prior_m_ < options_.min_travel_m || !(odom_dot_odom_ > 0.0))
    return 1.0;
  return std::clamp(matched_dot_odom_ / odom_dot_odom_, 1.0 - options_.max_correction,
                    1.0 + options_.max_correction);
}

Pose2 OdometryScale::Correct(const Pose2& odom_delta) const { return ScaleTranslation(odom_delta, scale()); }

}  // namespace twintag::mapping
