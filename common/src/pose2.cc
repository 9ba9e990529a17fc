#include "twintag/common/pose2.h"

#include <cmath>
#include <stdexcept>

#include "twintag/common/angles.h"

namespace twintag {

double NormalizeAngle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-c * x - s * y, s * x - c * y, NormalizeAngle(-yaw)};
}

Pose2 Pose2::operator*(const Pose2& rhs) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * rhs.x - s * rhs.y, y + s * rhs.x + c * rhs.y, NormalizeAngle(yaw + rhs.yaw)};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& point) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * point.x() - s * point.y(), y + s * point.x() + c * point.y()};
}

Eigen::Isometry3d Pose2::ToIsometry3(double z_m) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(x, y, z_m);
  return out;
}

Pose2 Pose2::FromIsometry3(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d x_axis = pose.linear().col(0);
  return {pose.translation().x(), pose.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

Pose2 Interpolate(const Pose2& a, const Pose2& b, double fraction) {
  return {a.x + fraction * (b.x - a.x), a.y + fraction * (b.y - a.y),
          NormalizeAngle(a.yaw + fraction * NormalizeAngle(b.yaw - a.yaw))};
}

Eigen::Isometry3d IsometryFromTranslationQuaternion(const Eigen::Vector3d& translation,
                                                    const Eigen::Vector4d& quaternion_xyzw) {
  const double norm = quaternion_xyzw.norm();
  if (!(norm > 1e-9) || !std::isfinite(norm)) {
    throw std::invalid_argument("quaternion has zero or non-finite norm");
  }
  const Eigen::Quaterniond q(quaternion_xyzw[3] / norm, quaternion_xyzw[0] / norm, quaternion_xyzw[1] / norm,
                             quaternion_xyzw[2] / norm);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q.toRotationMatrix();
  out.translation() = translation;
  return out;
}

}  // namespace twintag
