#include "twintag/localization/motion_model.h"

#include <algorithm>
#include <cmath>

#include "twintag/common/angles.h"

namespace twintag::localization {
namespace {

// A rotation of nearly pi is a small rotation backwards; its noise should be
// that of the small one (the robot reversing).
double RotationForNoise(double rotation) {
  return std::min(std::abs(NormalizeAngle(rotation)), std::abs(NormalizeAngle(rotation - kPi)));
}

// One standard normal stream per call of Sample, scaled per draw: the
// polar method makes pairs, and a fresh distribution per draw wastes one.
class Normal {
 public:
  explicit Normal(std::mt19937_64* rng) : rng_(rng) {}
  double operator()(double stddev) { return stddev > 0.0 ? stddev * unit_(*rng_) : 0.0; }

 private:
  std::mt19937_64* rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace

DiffDriveMotionModel::Increment DiffDriveMotionModel::Decompose(const Pose2& before,
                                                                const Pose2& after) const {
  Increment inc;
  const double dx = after.x - before.x;
  const double dy = after.y - before.y;
  inc.trans = std::hypot(dx, dy);
  // Below 1 cm the travel bearing is noise; attribute the motion to rotation.
  inc.rot1 = inc.trans < 0.01 ? 0.0 : NormalizeAngle(std::atan2(dy, dx) - before.yaw);
  inc.rot2 = NormalizeAngle(after.yaw - before.yaw - inc.rot1);
  const double rot1_noise = RotationForNoise(inc.rot1);
  const double rot2_noise = RotationForNoise(inc.rot2);
  const double trans2 = inc.trans * inc.trans;
  inc.sd_rot1 = std::sqrt(noise_.alpha1 * rot1_noise * rot1_noise + noise_.alpha2 * trans2);
  inc.sd_trans = std::sqrt(noise_.alpha3 * trans2 + noise_.alpha4 * rot1_noise * rot1_noise +
                           noise_.alpha4 * rot2_noise * rot2_noise);
  inc.sd_rot2 = std::sqrt(noise_.alpha1 * rot2_noise * rot2_noise + noise_.alpha2 * trans2);
  return inc;
}

void DiffDriveMotionModel::Sample(const Pose2& before, const Pose2& after, std::vector<Particle>* particles,
                                  std::mt19937_64* rng) const {
  const Increment inc = Decompose(before, after);
  Normal gaussian(rng);
  for (Particle& p : *particles) {
    const double r1 = inc.rot1 - gaussian(inc.sd_rot1);
    const double t = inc.trans - gaussian(inc.sd_trans);
    const double r2 = inc.rot2 - gaussian(inc.sd_rot2);
    Pose2& pose = p.map_from_base;
    pose.x += t * std::cos(pose.yaw + r1);
    pose.y += t * std::sin(pose.yaw + r1);
    pose.yaw = NormalizeAngle(pose.yaw + r1 + r2);
  }
}

Eigen::Matrix3d DiffDriveMotionModel::Covariance(const Pose2& before, const Pose2& after,
                                                 double heading) const {
  const Increment inc = Decompose(before, after);
  const double c = std::cos(heading + inc.rot1), s = std::sin(heading + inc.rot1);
  Eigen::Matrix3d jacobian;  // d(x, y, yaw) / d(rot1, trans, rot2).
  jacobian << -inc.trans * s, c, 0.0, inc.trans * c, s, 0.0, 1.0, 0.0, 1.0;
  const Eigen::Vector3d variance(inc.sd_rot1 * inc.sd_rot1, inc.sd_trans * inc.sd_trans,
                                 inc.sd_rot2 * inc.sd_rot2);
  return jacobian * variance.asDiagonal() * jacobian.transpose();
}

OmniMotionModel::Increment OmniMotionModel::Decompose(const Pose2& before, const Pose2& after) const {
  Increment inc;
  const double dx = after.x - before.x;
  const double dy = after.y - before.y;
  inc.trans = std::hypot(dx, dy);
  inc.rot = NormalizeAngle(after.yaw - before.yaw);
  // Travel bearing relative to the heading; the particle applies it to its own.
  inc.bearing = inc.trans < 1e-9 ? 0.0 : NormalizeAngle(std::atan2(dy, dx) - before.yaw);
  const double trans2 = inc.trans * inc.trans, rot2 = inc.rot * inc.rot;
  inc.sd_trans = std::sqrt(noise_.alpha3 * trans2 + noise_.alpha1 * rot2);
  inc.sd_rot = std::sqrt(noise_.alpha4 * rot2 + noise_.alpha2 * trans2);
  inc.sd_strafe = std::sqrt(noise_.alpha1 * rot2 + noise_.alpha5 * trans2);
  return inc;
}

void OmniMotionModel::Sample(const Pose2& before, const Pose2& after, std::vector<Particle>* particles,
                             std::mt19937_64* rng) const {
  const Increment inc = Decompose(before, after);
  Normal gaussian(rng);
  for (Particle& p : *particles) {
    Pose2& pose = p.map_from_base;
    const double heading = pose.yaw + inc.bearing;
    const double c = std::cos(heading), s = std::sin(heading);
    const double t = inc.trans + gaussian(inc.sd_trans);
    const double strafe = gaussian(inc.sd_strafe);
    pose.x += t * c - strafe * s;
    pose.y += t * s + strafe * c;
    pose.yaw = NormalizeAngle(pose.yaw + inc.rot + gaussian(inc.sd_rot));
  }
}

Eigen::Matrix3d OmniMotionModel::Covariance(const Pose2& before, const Pose2& after, double heading) const {
  const Increment inc = Decompose(before, after);
  const double c = std::cos(heading + inc.bearing), s = std::sin(heading + inc.bearing);
  Eigen::Matrix3d jacobian;  // d(x, y, yaw) / d(trans, strafe, rot).
  jacobian << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Vector3d variance(inc.sd_trans * inc.sd_trans, inc.sd_strafe * inc.sd_strafe,
                                 inc.sd_rot * inc.sd_rot);
  return jacobian * variance.asDiagonal() * jacobian.transpose();
}

}  // namespace twintag::localization
