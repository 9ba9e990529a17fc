#include "twintag/common/pose2.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twintag {
namespace {

constexpr double kTol = 1e-12;

TEST(Pose2, NormalizeAngleWrapsIntoHalfOpenRange) {
  EXPECT_NEAR(NormalizeAngle(3.0 * M_PI), -M_PI, kTol);
  EXPECT_NEAR(NormalizeAngle(-0.5), -0.5, kTol);
  EXPECT_NEAR(NormalizeAngle(2.0 * M_PI + 0.25), 0.25, kTol);
  EXPECT_LT(NormalizeAngle(M_PI), M_PI);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  const Pose2 map_from_base(1.5, -2.0, 0.7);
  const Pose2 identity = map_from_base * map_from_base.inverse();
  EXPECT_NEAR(identity.x, 0.0, kTol);
  EXPECT_NEAR(identity.y, 0.0, kTol);
  EXPECT_NEAR(identity.yaw, 0.0, kTol);
}

TEST(Pose2, TransformsPointsLikeIsometry3) {
  const Pose2 map_from_base(1.0, 2.0, M_PI / 2);
  const Eigen::Vector2d point_in_map = map_from_base * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(point_in_map.x(), 1.0, kTol);
  EXPECT_NEAR(point_in_map.y(), 3.0, kTol);
  const Eigen::Vector3d lifted = map_from_base.ToIsometry3(0.5) * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_NEAR(lifted.x(), 1.0, kTol);
  EXPECT_NEAR(lifted.y(), 3.0, kTol);
  EXPECT_NEAR(lifted.z(), 0.5, kTol);
  const Pose2 back = Pose2::FromIsometry3(map_from_base.ToIsometry3());
  EXPECT_NEAR(back.yaw, M_PI / 2, kTol);
}

TEST(Pose2, InterpolatesYawAcrossTheWrap) {
  const Pose2 a(0.0, 0.0, M_PI - 0.1), b(2.0, 0.0, -M_PI + 0.1);
  const Pose2 mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(mid.x, 1.0, kTol);
  EXPECT_NEAR(std::abs(mid.yaw), M_PI, 1e-9);
}

TEST(Pose2, RejectsZeroQuaternion) {
  EXPECT_THROW(IsometryFromTranslationQuaternion(Eigen::Vector3d::Zero(), Eigen::Vector4d::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace twintag
