#include "twintag/sim/odometry_model.h"

#include <cmath>

namespace twintag::sim {

Pose2 OdometryModel::Corrupt(const Pose2& true_increment, std::mt19937_64& rng) const {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double distance = std::hypot(true_increment.x, true_increment.y);
  const double turn = std::abs(true_increment.yaw);
  const double trans_sigma = std::sqrt(noise_.trans_per_sqrt_m * noise_.trans_per_sqrt_m * distance +
                                       noise_.trans_per_sqrt_rad * noise_.trans_per_sqrt_rad * turn);
  const double rot_sigma = std::sqrt(noise_.rot_per_sqrt_rad * noise_.rot_per_sqrt_rad * turn +
                                     noise_.rot_per_sqrt_m * noise_.rot_per_sqrt_m * distance);
  const double scale = 1.0 + noise_.scale_bias;
  Pose2 reported;
  if (drive_ == DriveType::kDiff) {
    // Wheels measure along the heading only: the error is in the travelled
    // distance; sideways error comes from the heading error.
    const double along = distance > 0.0 ? (true_increment.x >= 0.0 ? 1.0 : -1.0) : 0.0;
    reported.x = scale * true_increment.x + along * trans_sigma * unit(rng);
    reported.y = scale * true_increment.y;
  } else {
    reported.x = scale * true_increment.x + trans_sigma * unit(rng);
    reported.y = scale * true_increment.y + trans_sigma * unit(rng);
  }
  reported.yaw = true_increment.yaw + noise_.yaw_bias_per_m * distance + rot_sigma * unit(rng);
  return reported;
}

std::vector<OdomSample> SimulateOdometry(const TruthTrajectory& truth, const OdometrySim& spec,
                                         DriveType drive, std::mt19937_64& rng) {
  const OdometryModel model(spec.noise, drive);
  // Integrate at the truth rate, then sample.
  std::vector<Pose2> odom_from_base(truth.samples.size());
  for (size_t i = 1; i < truth.samples.size(); ++i) {
    Pose2 increment;
    if (!truth.samples[i].teleported) {
      increment = truth.samples[i - 1].map_from_base.inverse() * truth.samples[i].map_from_base;
    }
    // Rounding leaves ~1e-16 increments while standing; those are not motion.
    const bool moving = std::abs(increment.x) + std::abs(increment.y) + std::abs(increment.yaw) > 1e-9;
    odom_from_base[i] =
        moving ? odom_from_base[i - 1] * model.Corrupt(increment, rng) : odom_from_base[i - 1];
  }
  std::vector<OdomSample> out;
  const double period = 1.0 / spec.rate_hz;
  for (long k = 0;; ++k) {
    const double t = k * period;
    if (t > truth.duration() + 1e-9) break;
    const double position = t / truth.dt_s;
    const size_t i = static_cast<size_t>(std::floor(position));
    OdomSample sample;
    sample.t = t;
    if (i + 1 < odom_from_base.size()) {
      sample.odom_from_base = Interpolate(odom_from_base[i], odom_from_base[i + 1], position - i);
    } else {
      sample.odom_from_base = odom_from_base.back();
    }
    out.push_back(sample);
  }
  return out;
}

}  // namespace twintag::sim
