#pragma once
// Names, definitions and type hashes of the messages in messages.h, from one
// table of their .msg fields (type_support.cc):
//  - the ROS 2 name (sensor_msgs/msg/LaserScan) and the ROS 1 name;
//  - the definition rosbag2 stores with a topic (MCAP schema encoding
//    "ros2msg", sqlite3 message_definitions): the type's fields, then each
//    type it uses after a line of 80 '=' and "MSG: std_msgs/Header";
//  - the RIHS01 type hash that Iron and later put in bags and on the wire,
//    computed as rosidl_generator_type_description does (a SHA-256 of the
//    type description's JSON without default values).

#include <optional>
#include <string>
#include <vector>

#include "twintag/rosmsg/messages.h"

namespace twintag::rosmsg {

template <typename M>
struct TypeName;  // TypeName<LaserScan>::value == "sensor_msgs/msg/LaserScan"

#define TWINTAG_ROSMSG_TYPE(Type, name)        \
  template <>                                  \
  struct TypeName<Type> {                      \
    static constexpr const char* value = name; \
  };
TWINTAG_ROSMSG_TYPE(LaserScan, "sensor_msgs/msg/LaserScan")
TWINTAG_ROSMSG_TYPE(Image, "sensor_msgs/msg/Image")
TWINTAG_ROSMSG_TYPE(CompressedImage, "sensor_msgs/msg/CompressedImage")
TWINTAG_ROSMSG_TYPE(CameraInfo, "sensor_msgs/msg/CameraInfo")
TWINTAG_ROSMSG_TYPE(Odometry, "nav_msgs/msg/Odometry")
TWINTAG_ROSMSG_TYPE(OccupancyGrid, "nav_msgs/msg/OccupancyGrid")
TWINTAG_ROSMSG_TYPE(TFMessage, "tf2_msgs/msg/TFMessage")
TWINTAG_ROSMSG_TYPE(TransformStamped, "geometry_msgs/msg/TransformStamped")
TWINTAG_ROSMSG_TYPE(PoseStamped, "geometry_msgs/msg/PoseStamped")
TWINTAG_ROSMSG_TYPE(PoseWithCovarianceStamped, "geometry_msgs/msg/PoseWithCovarianceStamped")
#undef TWINTAG_ROSMSG_TYPE

// "sensor_msgs/msg/LaserScan" -> "sensor_msgs/LaserScan" (ROS 1, and the
// names bags and dataset summaries show); names without "/msg/" unchanged.
std::string Ros1Name(const std::string& type);
// "sensor_msgs/LaserScan" -> "sensor_msgs/msg/LaserScan"; ROS 2 names unchanged.
std::string Ros2Name(const std::string& type);

// The ros2msg definition with its dependencies; nullopt for a type not in
// the table. Accepts either spelling of the name.
std::optional<std::string> MessageDefinition(const std::string& type);

// "RIHS01_<64 hex digits>"; nullopt for a type not in the table.
std::optional<std::string> TypeHash(const std::string& type);

// Every type in the table (top-level and nested), ROS 2 names.
std::vector<std::string> KnownTypes();

std::string Sha256Hex(const std::string& bytes);

}  // namespace twintag::rosmsg
