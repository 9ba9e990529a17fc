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
    AddSegment(odometry_since_anchor_, anchor_local_from_base_.inverse() * local_from_base);
  }
  anchored_ = true;
  anchor_local_from_base_ = local_from_base;
  odometry_since_anchor_ = Pose2();
}

void OdometryScale::AddSegment(const Pose2& odom_motion, const Pose2& matched_motion) {
  const Eigen::Vector2d odom = odom_motion.translation(), matched = matched_motion.translation();
  const double odom_m = odom.norm();
  // Stale odometry, a wheel slipping: not the scale.
  if (std::abs(matched.norm() - odom_m) > options_.max_segment_mismatch * odom_m) return;
  const double fade = std::exp(-odom_m / options_.memory_m);
  matched_dot_odom_ = fade * matched_dot_odom_ + matched.dot(odom);
  odom_dot_odom_ = fade * odom_dot_odom_ + odom.squaredNorm();
  travel_m_ += odom_m;

  const Eigen::Vector2d u = odom / odom_m;
  const double a = matched.dot(u);
  const double lateral = matched.x() * -u.y() + matched.y() * u.x();
  sum_aa_ += a * a;
  sum_ab_ += a * odom_m;
  sum_bb_ += odom_m * odom_m;
  sum_lateral2_ += lateral * lateral;
  const double yaw_error = NormalizeAngle(matched_motion.yaw - odom_motion.yaw);
  const double turn = std::abs(NormalizeAngle(odom_motion.yaw));
  const double r2 = yaw_error * yaw_error;
  yaw_bt_ += odom_m * turn;
  yaw_tt_ += turn * turn;
  yaw_rb_ += r2 * odom_m;
  yaw_rt_ += r2 * turn;
  ++segments_;
}

OdometryNoise OdometryScale::noise() const {
  OdometryNoise n;
  if (segments_ < kMinNoiseSegments || !(travel_m_ > 0.0)) return n;
  const double k = scale();
  // Variance per metre: the residuals' squares over the length they span.
  // The scan matches' own errors at both ends are in them too (a few mm):
  // the estimate errs on the large side.
  const double along2 = std::max(0.0, sum_aa_ - 2.0 * k * sum_ab_ + k * k * sum_bb_) / travel_m_;
  n.along_per_sqrt_m = std::sqrt(along2);
  n.lateral_per_sqrt_m = std::sqrt(sum_lateral2_ / travel_m_);
  // r^2 ~ q_m d + q_rad |turn|, least squares with both >= 0.
  double q_m = 0.0, q_rad = 0.0;
  const double det = sum_bb_ * yaw_tt_ - yaw_bt_ * yaw_bt_;
  if (det > 1e-9 * sum_bb_ * yaw_tt_ && det > 0.0) {
    q_m = (yaw_rb_ * yaw_tt_ - yaw_rt_ * yaw_bt_) / det;
    q_rad = (yaw_rt_ * sum_bb_ - yaw_rb_ * yaw_bt_) / det;
  }
  if (!(q_m >= 0.0 && q_rad >= 0.0)) {
    // One term alone: the one that fits the better.
    const double only_m = yaw_rb_ / sum_bb_;
    const double only_rad = yaw_tt_ > 0.0 ? yaw_rt_ / yaw_tt_ : 0.0;
    const double left_m = -only_m * yaw_rb_, left_rad = -only_rad * yaw_rt_;  // Change in the residual.
    if (left_m <= left_rad) {
      q_m = only_m, q_rad = 0.0;
    } else {
      q_m = 0.0, q_rad = only_rad;
    }
  }
  n.yaw_per_sqrt_m = std::sqrt(std::max(0.0, q_m));
  n.yaw_per_sqrt_rad = std::sqrt(std::max(0.0, q_rad));
  n.segments = segments_;
  return n;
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
