// CDR as ROS 2 writes it: byte layouts checked by hand against the XCDR1
// rules, round trips in both byte orders, and bad input refused by name.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "twintag/rosmsg/cdr_messages.h"

namespace twintag::rosmsg {
namespace {

TEST(Cdr, HeaderLayoutIsAlignedFromAfterTheEncapsulation) {
  TransformStamped t;
  t.header.stamp = {7, 9};
  t.header.frame_id = "ab";
  t.child_frame_id = "c";
  t.transform.translation.x = 1.0;
  const std::vector<uint8_t> bytes = EncodeCdr(t);
  const std::vector<uint8_t> expected_start = {
      0x00, 0x01, 0x00, 0x00,                         // CDR_LE
      7,    0,    0,    0,    9,   0,   0,    0,      // stamp
      3,    0,    0,    0,    'a', 'b', 0,            // frame_id with its NUL
      0,                                              // pad to 4
      2,    0,    0,    0,    'c', 0,                 // child_frame_id
      0,    0,                                        // pad to 8 (offset 24 after the header)
      0,    0,    0,    0,    0,   0,   0xf0, 0x3f};  // translation.x = 1.0
  ASSERT_GE(bytes.size(), expected_start.size());
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin(), bytes.begin() + expected_start.size()), expected_start);
  EXPECT_EQ(bytes.size(), 4u + 24u + 7 * 8u);  // 3 + 4 doubles after the strings.
}

TEST(Cdr, EveryMessageRoundTripsInBothByteOrders) {
  LaserScan scan;
  scan.header = {{1700000000, 123456789}, "laser"};
  scan.angle_min = -1.5f;
  scan.angle_increment = 0.01f;
  scan.ranges = {1.0f, std::numeric_limits<float>::infinity(), std::nanf(""), 0.0f};
  scan.intensities = {3.0f};
  CameraInfo info;
  info.header.frame_id = "camera";
  info.distortion_model = "plumb_bob";
  info.d = {0.1, -0.2, 0.0, 0.0, 0.03};
  info.k = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  info.roi.do_rectify = true;
  Odometry odom;
  odom.child_frame_id = "base_link";
  odom.pose.covariance[35] = 0.5;
  odom.twist.twist.angular.z = -0.25;
  OccupancyGrid grid;
  grid.info.resolution = 0.05f;
  grid.info.width = 2;
  grid.data = {-1, 0, 100, 50};
  for (Endian endian : {Endian::kLittle, Endian::kBig}) {
    const LaserScan s = DecodeCdr<LaserScan>(EncodeCdr(scan, endian));
    EXPECT_EQ(s.header.stamp.nanosec, 123456789u);
    ASSERT_EQ(s.ranges.size(), 4u);
    EXPECT_TRUE(std::isinf(s.ranges[1]));
    EXPECT_TRUE(std::isnan(s.ranges[2]));
    EXPECT_EQ(s.intensities, scan.intensities);
    const CameraInfo c = DecodeCdr<CameraInfo>(EncodeCdr(info, endian));
    EXPECT_EQ(c.d, info.d);
    EXPECT_EQ(c.k, info.k);
    EXPECT_TRUE(c.roi.do_rectify);
    const Odometry o = DecodeCdr<Odometry>(EncodeCdr(odom, endian));
    EXPECT_EQ(o.pose.covariance[35], 0.5);
    EXPECT_EQ(o.twist.twist.angular.z, -0.25);
    EXPECT_EQ(o.pose.pose.orientation.w, 1.0);
    EXPECT_EQ(DecodeCdr<OccupancyGrid>(EncodeCdr(grid, endian)).data, grid.data);
  }
  // The big-endian encoding is a different byte stream of the same message.
  EXPECT_NE(EncodeCdr(scan, Endian::kLittle), EncodeCdr(scan, Endian::kBig));
}

TEST(Cdr, NonAsciiFrameIdsKeepTheirUtf8Bytes) {
  Header header;
  header.frame_id = "kamera_\xc3\xa4\xc3\xb6";  // "kamera_äö": 11 bytes, 9 characters.
  const std::vector<uint8_t> bytes = EncodeCdr(header);
  EXPECT_EQ(bytes[12], 12u);  // Length counts UTF-8 bytes and the NUL.
  EXPECT_EQ(DecodeCdr<Header>(bytes).frame_id, header.frame_id);
}

TEST(Cdr, ALyingLengthIsRefusedByFieldNotAllocated) {
  LaserScan scan;
  scan.ranges = {1.0f, 2.0f};
  std::vector<uint8_t> bytes = EncodeCdr(scan);
  // ranges' count follows the 4-byte frame_id "" (length 1, NUL, pad) and 7 floats.
  const size_t count_at = 4 + 8 + 8 + 7 * 4;
  ASSERT_EQ(bytes[count_at], 2u);
  bytes[count_at] = 0xff;
  bytes[count_at + 1] = 0xff;
  bytes[count_at + 2] = 0xff;
  bytes[count_at + 3] = 0xff;
  try {
    DecodeCdr<LaserScan>(bytes);
    FAIL() << "decoded a sequence longer than its message";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("field ranges"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4294967295"), std::string::npos) << e.what();
  }
  std::vector<uint8_t> string_lie = EncodeCdr(Header{{0, 0}, "frame"});
  string_lie[12] = 200;
  EXPECT_THROW(DecodeCdr<Header>(string_lie), CdrError);
  std::vector<uint8_t> short_message = EncodeCdr(scan);
  short_message.resize(short_message.size() - 3);
  EXPECT_THROW(DecodeCdr<LaserScan>(short_message), CdrError);
}

TEST(Cdr, OtherEncapsulationsAreRefusedByName) {
  std::vector<uint8_t> bytes = EncodeCdr(Header{});
  bytes[1] = 0x07;  // CDR2_LE (XCDR2)
  try {
    DecodeCdr<Header>(bytes);
    FAIL();
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("CDR2_LE"), std::string::npos) << e.what();
  }
  bytes[1] = 0x42;
  try {
    DecodeCdr<Header>(bytes);
    FAIL();
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown (0x0042)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodeCdr<Header>(std::vector<uint8_t>{0x00}), CdrError);
}

TEST(Time, SecondsAndNanosecondsAsRosTimeComputesThem) {
  EXPECT_EQ(Time::FromSeconds(1.5).nanosec, 500000000u);
  EXPECT_EQ(Time::FromSeconds(2.9999999999).sec, 3);  // Rounds into the next second, as ros::Time does.
  EXPECT_EQ(Time::FromSeconds(2.9999999999).nanosec, 0u);
  EXPECT_EQ(Time::FromNanoseconds(1234567890123).sec, 1234);
  EXPECT_EQ(Time::FromNanoseconds(1234567890123).nanosec, 567890123u);
  EXPECT_DOUBLE_EQ((Time{1234, 567890123}.Seconds()), 1234.567890123);
}

}  // namespace
}  // namespace twintag::rosmsg
