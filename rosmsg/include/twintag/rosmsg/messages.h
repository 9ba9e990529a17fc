#pragma once
// The ROS messages twintag reads and writes, as plain structs with ROS 2's
// field names and order (sensor_msgs, nav_msgs, geometry_msgs, tf2_msgs,
// std_msgs, builtin_interfaces). No middleware type: the ROS 1 bag path, the
// ROS 2 bag path and the nodes convert to and from these, so every
// convention (REP 117, beam grids, image encodings) has one owner.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace twintag::rosmsg {

struct Time {  // builtin_interfaces/Time (ROS 1: uint32 secs, nsecs).
  int32_t sec = 0;
  uint32_t nanosec = 0;
  bool IsZero() const { return sec == 0 && nanosec == 0; }
  // As ros::Time::toSec() computes it, so both paths give the same double.
  double Seconds() const { return static_cast<double>(sec) + 1e-9 * static_cast<double>(nanosec); }
  static Time FromNanoseconds(int64_t ns);
  static Time FromSeconds(double t);  // Rounded to the nanosecond, as ros::Time(double).
};

struct Header {
  Time stamp;
  std::string frame_id;
};

struct Vector3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
using Point = Vector3;  // Same fields, same wire.
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
struct Pose {
  Point position;
  Quaternion orientation;
};
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
};
struct Twist {
  Vector3 linear, angular;
};
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
};
struct Transform {
  Vector3 translation;
  Quaternion rotation;
};

struct TransformStamped {  // geometry_msgs/TransformStamped
  Header header;
  std::string child_frame_id;
  Transform transform;
};
struct TFMessage {  // tf2_msgs/TFMessage
  std::vector<TransformStamped> transforms;
};
struct PoseStamped {  // geometry_msgs/PoseStamped
  Header header;
  Pose pose;
};
struct PoseWithCovarianceStamped {  // geometry_msgs/PoseWithCovarianceStamped
  Header header;
  PoseWithCovariance pose;
};
struct Odometry {  // nav_msgs/Odometry
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};

struct LaserScan {  // sensor_msgs/LaserScan
  Header header;
  float angle_min = 0.0f, angle_max = 0.0f, angle_increment = 0.0f;
  float time_increment = 0.0f, scan_time = 0.0f;
  float range_min = 0.0f, range_max = 0.0f;
  std::vector<float> ranges;
  std::vector<float> intensities;
};

struct Image {  // sensor_msgs/Image
  Header header;
  uint32_t height = 0, width = 0;
  std::string encoding;
  uint8_t is_bigendian = 0;
  uint32_t step = 0;
  std::vector<uint8_t> data;
};

struct CompressedImage {  // sensor_msgs/CompressedImage
  Header header;
  std::string format;
  std::vector<uint8_t> data;
};

struct RegionOfInterest {
  uint32_t x_offset = 0, y_offset = 0, height = 0, width = 0;
  bool do_rectify = false;
};
struct CameraInfo {  // sensor_msgs/CameraInfo (ROS 1 spells d, k, r, p as D, K, R, P)
  Header header;
  uint32_t height = 0, width = 0;
  std::string distortion_model;
  std::vector<double> d;
  std::array<double, 9> k{};
  std::array<double, 9> r{};
  std::array<double, 12> p{};
  uint32_t binning_x = 0, binning_y = 0;
  RegionOfInterest roi;
};

struct MapMetaData {
  Time map_load_time;
  float resolution = 0.0f;
  uint32_t width = 0, height = 0;
  Pose origin;
};
struct OccupancyGrid {  // nav_msgs/OccupancyGrid
  Header header;
  MapMetaData info;
  std::vector<int8_t> data;
};

}  // namespace twintag::rosmsg
