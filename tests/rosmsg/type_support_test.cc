// Type names, definitions and RIHS01 hashes against what ROS 2 itself
// generates (rosidl_generator_c's *__description.c and *__struct.h of Jazzy).

#include "twintag/rosmsg/type_support.h"

#include <gtest/gtest.h>

namespace twintag::rosmsg {
namespace {

TEST(TypeSupport, Sha256OfTheStandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

TEST(TypeSupport, TypeHashesAreRosidlsOwn) {
  // The values rosidl_generator_c writes for Jazzy's messages.
  EXPECT_EQ(*TypeHash("builtin_interfaces/msg/Time"),
            "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197");
  EXPECT_EQ(*TypeHash("std_msgs/msg/Header"),
            "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01");
  EXPECT_EQ(*TypeHash("geometry_msgs/msg/Point"),
            "RIHS01_6963084842a9b04494d6b2941d11444708d892da2f4b09843b9c43f42a7f6881");
  EXPECT_EQ(*TypeHash("geometry_msgs/msg/Quaternion"),
            "RIHS01_8a765f66778c8ff7c8ab94afcc590a2ed5325a1d9a076ffff38fbce36f458684");
  EXPECT_EQ(*TypeHash("sensor_msgs/msg/LaserScan"),
            "RIHS01_64c191398013af96509d518dac71d5164f9382553fce5c1f8cca5be7924bd828");
  EXPECT_EQ(TypeHash("sensor_msgs/LaserScan"), TypeHash("sensor_msgs/msg/LaserScan"));
  EXPECT_FALSE(TypeHash("sensor_msgs/msg/PointCloud2").has_value());
}

TEST(TypeSupport, DefinitionsListEachDependencyOnceAsRosbag2Does) {
  const std::string d = *MessageDefinition("nav_msgs/msg/Odometry");
  EXPECT_EQ(d.rfind("std_msgs/Header header\n", 0), 0u);
  const std::string separator = std::string(80, '=') + "\nMSG: ";
  EXPECT_NE(d.find(separator + "std_msgs/Header\n"), std::string::npos);
  EXPECT_NE(d.find(separator + "geometry_msgs/PoseWithCovariance\n"), std::string::npos);
  // Point is used by Pose only; Vector3 by Twist (twice) and is listed once.
  size_t vector3 = 0;
  for (size_t at = d.find("MSG: geometry_msgs/Vector3\n"); at != std::string::npos;
       at = d.find("MSG: geometry_msgs/Vector3\n", at + 1)) {
    ++vector3;
  }
  EXPECT_EQ(vector3, 1u);
  EXPECT_EQ(d.find("/msg/"), std::string::npos);  // Dependencies are named without /msg/.
}

TEST(TypeSupport, NamesInBothSpellings) {
  EXPECT_EQ(Ros1Name("sensor_msgs/msg/Image"), "sensor_msgs/Image");
  EXPECT_EQ(Ros1Name("sensor_msgs/Image"), "sensor_msgs/Image");
  EXPECT_EQ(Ros2Name("tf2_msgs/TFMessage"), "tf2_msgs/msg/TFMessage");
  EXPECT_STREQ(TypeName<CameraInfo>::value, "sensor_msgs/msg/CameraInfo");
}

}  // namespace
}  // namespace twintag::rosmsg
