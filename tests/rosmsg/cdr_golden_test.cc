// twintag's CDR encoder against golden byte vectors written by an independent
// implementation: Foxglove's @foxglove/rosmsg2-serialization
// (tools/ros2-interop/bagtool.mjs golden tests/data/cdr), for the same values.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "testing/temp_dir.h"
#include "twintag/rosmsg/cdr_messages.h"

namespace twintag::rosmsg {
namespace {

std::vector<uint8_t> Golden(const std::string& name) {
  const std::string path = twintag::testing::SourceDir() + "/tests/data/cdr/" + name + ".cdr";
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Header MakeHeader(const std::string& frame) { return {{1700000000, 123456789}, frame}; }
Pose MakePose() { return {{1.5, -2.25, 0.125}, {0, 0, 0.6, 0.8}}; }
std::array<double, 36> Covariance() {
  std::array<double, 36> c{};
  for (size_t i = 0; i < c.size(); ++i) c[i] = i * 0.5;
  return c;
}

// The same values as goldenValues() in bagtool.mjs.
template <typename M>
void ExpectGolden(const std::string& name, const M& message) {
  const std::vector<uint8_t> golden = Golden(name);
  EXPECT_EQ(EncodeCdr(message), golden) << name;
  EXPECT_EQ(EncodeCdr(DecodeCdr<M>(golden)), golden) << name << " does not decode to the same message";
}

TEST(CdrGolden, EveryMessageTypeMatchesFoxglovesEncoderByteForByte) {
  LaserScan scan;
  scan.header = MakeHeader("laser");
  scan.angle_min = -1.5707963705062866f;
  scan.angle_max = 1.5707963705062866f;
  scan.angle_increment = 0.01745329238474369f;
  scan.scan_time = 0.07999999821186066f;
  scan.range_min = 0.10000000149011612f;
  scan.range_max = 30.0f;
  scan.ranges = {1.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), 0.5f,
                 29.999000549316406f};
  scan.intensities = {7.0f};
  ExpectGolden("sensor_msgs__LaserScan", scan);

  Image image;
  image.header = MakeHeader("camera");
  image.height = 2;
  image.width = 3;
  image.encoding = "mono8";
  image.step = 3;
  image.data = {1, 2, 3, 4, 5, 6};
  ExpectGolden("sensor_msgs__Image", image);

  CompressedImage compressed{MakeHeader("camera"), "mono8; png compressed mono8", {0x89, 0x50, 0x4e, 0x47}};
  ExpectGolden("sensor_msgs__CompressedImage", compressed);

  CameraInfo info;
  info.header = MakeHeader("camera");
  info.height = 480;
  info.width = 640;
  info.distortion_model = "plumb_bob";
  info.d = {0.1, -0.2, 0.001, 0.002, 0.03};
  info.k = {500, 0, 319.5, 0, 501, 239.5, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {500, 0, 319.5, 0, 0, 501, 239.5, 0, 0, 0, 1, 0};
  ExpectGolden("sensor_msgs__CameraInfo", info);

  Odometry odom;
  odom.header = MakeHeader("odom");
  odom.child_frame_id = "base_link";
  odom.pose = {MakePose(), Covariance()};
  odom.twist.twist.linear.x = 0.5;
  odom.twist.twist.angular.z = -0.25;
  odom.twist.covariance = Covariance();
  ExpectGolden("nav_msgs__Odometry", odom);

  OccupancyGrid grid;
  grid.header = MakeHeader("map");
  grid.info = {{5, 6}, 0.05000000074505806f, 2, 2, MakePose()};
  grid.data = {-1, 0, 100, 50};
  ExpectGolden("nav_msgs__OccupancyGrid", grid);

  TFMessage tf;
  tf.transforms.push_back({MakeHeader("odom"), "base_link", {{1, 2, 0}, {0, 0, 0.6, 0.8}}});
  // A non-ASCII frame: its length counts UTF-8 bytes (the tool works around
  // @foxglove/cdr 3.5.0, which counts characters).
  tf.transforms.push_back(
      {MakeHeader("base_link"), "kamera_\xc3\xa4\xc3\xb6", {{0.2, 0, 0.5}, {-0.5, 0.5, -0.5, 0.5}}});
  ExpectGolden("tf2_msgs__TFMessage", tf);

  ExpectGolden("geometry_msgs__TransformStamped",
               TransformStamped{MakeHeader("base_link"), "laser", {{0.2, 0, 0.3}, {0, 0, 0, 1}}});
  ExpectGolden("geometry_msgs__PoseStamped", PoseStamped{MakeHeader("map"), MakePose()});
  ExpectGolden("geometry_msgs__PoseWithCovarianceStamped",
               PoseWithCovarianceStamped{MakeHeader("map"), {MakePose(), Covariance()}});
}

}  // namespace
}  // namespace twintag::rosmsg
