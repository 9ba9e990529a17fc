// The import's transform buffer: tf2's lookups without tf2.

#include "transform_tree.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twintag::rosbag_io {
namespace {

constexpr double kTolerance = 1e-12;

rosmsg::TransformStamped Edge(const std::string& parent, const std::string& child, double t, double x,
                              double yaw) {
  rosmsg::TransformStamped out;
  out.header = {rosmsg::Time::FromSeconds(t), parent};
  out.child_frame_id = child;
  out.transform.translation = {x, 0.0, 0.0};
  out.transform.rotation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
  return out;
}

TEST(TransformTree, InterpolatesDynamicEdgesAndComposesStaticOnes) {
  TransformTree tree;
  tree.Add(Edge("odom", "base_link", 10.0, 0.0, 0.0), false);
  tree.Add(Edge("odom", "base_link", 11.0, 1.0, M_PI / 2), false);
  tree.Add(Edge("/base_link", "laser", 0.0, 0.2, 0.0), true);  // A leading slash is the same frame.
  const auto mid = tree.At("odom", "base_link", 10.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->translation().x(), 0.5, kTolerance);
  EXPECT_NEAR(std::atan2(mid->linear()(1, 0), mid->linear()(0, 0)), M_PI / 4, kTolerance);  // Slerp.
  const auto laser = tree.At("odom", "laser", 11.0);
  ASSERT_TRUE(laser.has_value());
  EXPECT_NEAR(laser->translation().x(), 1.0, kTolerance);
  EXPECT_NEAR(laser->translation().y(), 0.2, kTolerance);
  // The other way round, through the common ancestor.
  const auto back = tree.At("laser", "odom", 11.0);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE((*back * *laser).isApprox(Eigen::Isometry3d::Identity(), kTolerance));
  EXPECT_FALSE(tree.At("odom", "base_link", 9.99).has_value());  // tf2 does not extrapolate.
  EXPECT_FALSE(tree.At("odom", "base_link", 11.01).has_value());
  std::string why;
  EXPECT_TRUE(tree.Latest("base_link", "laser", &why).has_value());
  const auto latest = tree.Latest("odom", "laser", &why);
  ASSERT_TRUE(latest.has_value()) << why;
  EXPECT_NEAR(latest->translation().x(), 1.0, kTolerance);
  EXPECT_FALSE(tree.Latest("odom", "camera", &why).has_value());
  EXPECT_NE(why.find("not connected"), std::string::npos) << why;
  EXPECT_EQ(tree.ChainStamps("odom", "laser", &why), (std::vector<double>{10.0, 11.0}));
  EXPECT_EQ(tree.FrameList(), "base_link, laser, odom");
}

}  // namespace
}  // namespace twintag::rosbag_io
