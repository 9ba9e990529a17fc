#pragma once
// SE(2) pose and the 2D/3D conversions used across twintag. Names follow
// target_from_source: map_from_base * point_in_base = point_in_map.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace twintag {

// Wraps an angle to [-pi, pi).
double NormalizeAngle(double angle_rad);

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Pose2() = default;
  Pose2(double x_m, double y_m, double yaw_rad) : x(x_m), y(y_m), yaw(yaw_rad) {}

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Matrix2d rotation() const;
  Pose2 inverse() const;
  Pose2 operator*(const Pose2& rhs) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;

  // Planar pose lifted to 3D at height z (rotation about +z only).
  Eigen::Isometry3d ToIsometry3(double z_m = 0.0) const;
  // Drops z and keeps the yaw of the rotated x axis.
  static Pose2 FromIsometry3(const Eigen::Isometry3d& pose);
};

// Linear interpolation of translation and shortest-arc interpolation of yaw.
Pose2 Interpolate(const Pose2& a, const Pose2& b, double fraction);

// Rigid transform from a translation and an (x, y, z, w) quaternion; the
// quaternion is normalised. Throws std::invalid_argument on a zero quaternion.
Eigen::Isometry3d IsometryFromTranslationQuaternion(const Eigen::Vector3d& translation,
                                                    const Eigen::Vector4d& quaternion_xyzw);

}  // namespace twintag
