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

void DiffDriveMotionModel::Sample(const Pose2& before, const Pose2& after, std::vector<Particle>* particles,
                                  std::mt19937_64* rng) const {
  const double dx = after.x - before.x;
  const double dy = after.y - before.y;
  const double trans = std::hypot(dx, dy);
  // Below 1 cm the travel bearing is noise; attribute the motion to rotation.
  const double rot1 = trans < 0.01 ? 0.0 : NormalizeAngle(std::atan2(dy, dx) - before.yaw);
  const double rot2 = NormalizeAngle(after.yaw - before.yaw - rot1);
  const double rot1_noise = RotationForNoise(rot1);
  const double rot2_noise = RotationForNoise(rot2);
  const double sd_rot1 = std::sqrt(noise_.alpha1 * rot1_noise * rot1_noise + noise_.alpha2 * trans * trans);
  const double sd_trans = std::sqrt(noise_.alpha3 * trans * trans + noise_.alpha4 * rot1_noise * rot1_noise +
                                    noise_.alpha4 * rot2_noise * rot2_noise);
  const double sd_rot2 = std::sqrt(noise_.alpha1 * rot2_noise * rot2_noise + noise_.alpha2 * trans * trans);
  Normal gaussian(rng);
  for (Particle& p : *particles) {
    const double r1 = rot1 - gaussian(sd_rot1);
    const double t = trans - gaussian(sd_trans);
    const double r2 = rot2 - gaussian(sd_rot2);
    Pose2& pose = p.map_from_base;
    pose.x += t * std::cos(pose.yaw + r1);
    pose.y += t * std::sin(pose.yaw + r1);
    pose.yaw = NormalizeAngle(pose.yaw + r1 + r2);
  }
}

void OmniMotionModel::Sample(const Pose2& before, const Pose2& after, std::vector<Particle>* particles,
                             std::mt19937_64* rng) const {
  const double dx = after.x - before.x;
  const double dy = after.y - before.y;
  const double trans = std::hypot(dx, dy);
  const double rot = NormalizeAngle(after.yaw - before.yaw);
  // Travel bearing relative to the heading; the particle applies it to its own.
  const double bearing = trans < 1e-9 ? 0.0 : NormalizeAngle(std::atan2(dy, dx) - before.yaw);
  const double sd_trans = std::sqrt(noise_.alpha3 * trans * trans + noise_.alpha1 * rot * rot);
  const double sd_rot = std::sqrt(noise_.alpha4 * rot * rot + noise_.alpha2 * trans * trans);
  const double sd_strafe = std::sqrt(noise_.alpha1 * rot * rot + noise_.alpha5 * trans * trans);
  Normal gaussian(rng);
  for (Particle& p : *particles) {
    Pose2& pose = p.map_from_base;
    const double heading = pose.yaw + bearing;
    const double c = std::cos(heading), s = std::sin(heading);
    const double t = trans + gaussian(sd_trans);
    const double strafe = gaussian(sd_strafe);
    pose.x += t * c - strafe * s;
    pose.y += t * s + strafe * c;
    pose.yaw = NormalizeAngle(pose.yaw + rot + gaussian(sd_rot));
  }
}

}  // namespace twintag::localization
