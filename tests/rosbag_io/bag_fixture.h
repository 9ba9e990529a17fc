#pragma once
// Small ROS 1 bags written in the test, one knob per bad-input case.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace twintag::testing {

struct SyntheticBag {
  int scans = 20;
  double scan_rate_hz = 10.0;
  double t0 = 100.0;
  int beams = 91;
  std::vector<std::string> scan_topics = {"/scan"};
  std::string laser_frame = "laser";
  bool odometry_topic = true;  // /odom (nav_msgs/Odometry)
  bool odometry_tf = true;     // /tf odom -> base_link
  bool tf_static = true;
  std::string tf_laser_frame = "laser";  // The frame /tf_static names.
  Eigen::Isometry3d base_from_laser = Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.05, 0.3));
  int images = 0;
  std::string image_encoding = "mono8";
  bool compressed_images = false;
  std::string distortion_model = "plumb_bob";
  bool camera_info = true;

  // Truth of what was written, for checks.
  double X(double t) const { return 0.1 * (t - t0); }
  double Yaw(double t) const { return 0.05 * (t - t0); }
  float Range(int scan, int beam) const { return 1.0f + 0.01f * beam + 0.001f * scan; }
};

void WriteSyntheticBag(const std::string& path, const SyntheticBag& spec);

}  // namespace twintag::testing
