#include "twintag/localization/learnt_odometry.h"

namespace twintag::localization {

LearntOdometry::LearntOdometry(const MotionModelParams& params)
    : params_(params),
      learnt_(mapping::OdometryScaleOptions()),
      noise_source_(params.odometry_noise_known() ? NoiseSource::kGiven : NoiseSource::kAlphas),
      error_model_({params.odometry_along_sigma, params.odometry_lateral_sigma,
                    params.odometry_yaw_sigma_per_m, params.odometry_yaw_sigma_per_rad}) {
  learnt_.SetPrior(params.odometry_scale, params.odometry_scale_prior_m);
}

Pose2 LearntOdometry::Scaled(const Pose2& raw_odom_from_base) const {
  if (!have_scan_) return raw_odom_from_base;
  return scaled_at_scan_ * mapping::ScaleTranslation(raw_at_scan_.inverse() * raw_odom_from_base, scale());
}

void LearntOdometry::AddScan(const Pose2& raw_odom_from_base, const std::optional<Pose2>& estimate,
                             bool fixed) {
  const Pose2 scaled = Scaled(raw_odom_from_base);
  if ((params_.learn_odometry_scale || params_.learn_odometry_noise) && have_scan_) {
    learnt_.AddScan(raw_at_scan_.inverse() * raw_odom_from_base, estimate ? *estimate : Pose2(), fixed);
    UpdateLearntNoise();
  }
  raw_at_scan_ = raw_odom_from_base;
  scaled_at_scan_ = scaled;
  have_scan_ = true;
}

double LearntOdometry::ScaleVariance() const {
  const double prior = params_.odometry_scale_sigma * params_.odometry_scale_sigma;
  if (!params_.learn_odometry_scale) return prior;
  // Each metre of segments taught the scale as much as the noise over a metre allows.
  const double along = error_model_.params().along_per_sqrt_m;
  return 1.0 / (1.0 / prior + learnt_.calibrated_travel_m() / (along * along));
}

void LearntOdometry::UpdateLearntNoise() {
  if (noise_source_ == NoiseSource::kGiven || !params_.learn_odometry_noise) return;
  const mapping::OdometryNoise learnt = learnt_.noise();
  if (!learnt.known() || learnt.segments == noise_segments_) return;
  if (noise_source_ == NoiseSource::kAlphas) noise_learnt_at_m_ = learnt_.calibrated_travel_m();
  noise_source_ = NoiseSource::kLearnt;
  noise_segments_ = learnt.segments;
  error_model_ = OdometryErrorModel(
      {learnt.along_per_sqrt_m, learnt.lateral_per_sqrt_m, learnt.yaw_per_sqrt_m, learnt.yaw_per_sqrt_rad});
}

}  // namespace twintag::localization
