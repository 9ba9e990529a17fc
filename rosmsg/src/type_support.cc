#include "twintag/rosmsg/type_support.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace twintag::rosmsg {

namespace {

// The fields of each .msg, as ROS 2 declares them (comments and default
// values dropped: neither is part of the wire or of the type hash).
const std::map<std::string, std::string>& Table() {
  static const std::map<std::string, std::string> table = {
      {"builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/msg/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/msg/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
      {"geometry_msgs/msg/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/msg/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/msg/Twist", "Vector3 linear\nVector3 angular\n"},
      {"geometry_msgs/msg/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/msg/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/msg/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"geometry_msgs/msg/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/msg/PoseWithCovarianceStamped", "std_msgs/Header header\nPoseWithCovariance pose\n"},
      {"tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"nav_msgs/msg/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"nav_msgs/msg/MapMetaData",
       "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
       "geometry_msgs/Pose origin\n"},
      {"nav_msgs/msg/OccupancyGrid", "std_msgs/Header header\nMapMetaData info\nint8[] data\n"},
      {"sensor_msgs/msg/LaserScan",
       "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
       "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
       "float32[] ranges\nfloat32[] intensities\n"},
      {"sensor_msgs/msg/Image",
       "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
       "uint32 step\nuint8[] data\n"},
      {"sensor_msgs/msg/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
      {"sensor_msgs/msg/RegionOfInterest",
       "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"},
      {"sensor_msgs/msg/CameraInfo",
       "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\n"
       "float64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\n"
       "RegionOfInterest roi\n"},
  };
  return table;
}

struct Field {
  std::string type;  // Base type: "float32", or a nested type's ROS 2 name.
  std::string name;
  bool nested = false;
  bool sequence = false;  // "[]"
  int array_size = 0;     // "[N]"
};

std::string Package(const std::string& ros2_name) { return ros2_name.substr(0, ros2_name.find('/')); }

std::vector<Field> ParseFields(const std::string& ros2_name) {
  std::vector<Field> fields;
  std::istringstream lines(Table().at(ros2_name));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    Field f;
    const size_t space = line.find(' ');
    std::string type = line.substr(0, space);
    f.name = line.substr(space + 1);
    if (const size_t bracket = type.find('['); bracket != std::string::npos) {
      const std::string size = type.substr(bracket + 1, type.size() - bracket - 2);
      if (size.empty()) {
        f.sequence = true;
      } else {
        f.array_size = std::stoi(size);
      }
      type = type.substr(0, bracket);
    }
    static const std::set<std::string> kPrimitives = {"bool",   "byte",    "char",    "int8",   "uint8",
                                                      "int16",  "uint16",  "int32",   "uint32", "int64",
                                                      "uint64", "float32", "float64", "string"};
    if (kPrimitives.count(type) == 0) {
      f.nested = true;
      type = type.find('/') == std::string::npos ? Package(ros2_name) + "/msg/" + type : Ros2Name(type);
    }
    f.type = type;
    fields.push_back(f);
  }
  return fields;
}

// rosidl's FieldType ids (type_description_interfaces/msg/FieldType.msg).
int TypeId(const Field& f) {
  static const std::map<std::string, int> kIds = {
      {"int8", 2},   {"uint8", 3}, {"int16", 4},  {"uint16", 5},   {"int32", 6},
      {"uint32", 7}, {"int64", 8}, {"uint64", 9}, {"float32", 10}, {"float64", 11},
      {"char", 13},  {"bool", 15}, {"byte", 16},  {"string", 17}};
  const int base = f.nested ? 1 : kIds.at(f.type);
  if (f.array_size > 0) return base + 48;
  if (f.sequence) return base + 144;
  return base;
}

// rosidl maps .msg char to uint8 and byte to octet before it describes a type.
Field Normalised(Field f) {
  if (f.type == "char") f.type = "uint8";
  return f;
}

std::string JsonString(const std::string& s) { return "\"" + s + "\""; }  // Names are plain ASCII.

std::string IndividualDescription(const std::string& ros2_name) {
  std::string out = "{\"type_name\": " + JsonString(ros2_name) + ", \"fields\": [";
  bool first = true;
  for (const Field& raw : ParseFields(ros2_name)) {
    const Field f = Normalised(raw);
    if (!first) out += ", ";
    first = false;
    out += "{\"name\": " + JsonString(f.name) + ", \"type\": {\"type_id\": " + std::to_string(TypeId(f)) +
           ", \"capacity\": " + std::to_string(f.array_size) +
           ", \"string_capacity\": 0, \"nested_type_name\": " + JsonString(f.nested ? f.type : "") + "}}";
  }
  return out + "]}";
}

void CollectReferences(const std::string& ros2_name, std::set<std::string>* out) {
  for (const Field& f : ParseFields(ros2_name)) {
    if (f.nested && out->insert(f.type).second) CollectReferences(f.type, out);
  }
}

// rosbag2's full text: depth first, each dependency once, named without /msg/.
void AppendDefinition(const std::string& ros2_name, std::set<std::string>* seen, std::string* out) {
  *out += Table().at(ros2_name);
  for (const Field& f : ParseFields(ros2_name)) {
    if (!f.nested || !seen->insert(f.type).second) continue;
    *out += "\n" + std::string(80, '=') + "\nMSG: " + Ros1Name(f.type) + "\n";
    AppendDefinition(f.type, seen, out);
  }
}

}  // namespace

Time Time::FromNanoseconds(int64_t ns) {
  int64_t sec = ns / 1000000000, rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    --sec;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(rem)};
}

Time Time::FromSeconds(double t) {
  // As ros::TimeBase::fromSec: floor the seconds, round the rest.
  int64_t sec = static_cast<int64_t>(std::floor(t));
  int64_t nsec = static_cast<int64_t>(std::llround((t - static_cast<double>(sec)) * 1e9));
  sec += nsec / 1000000000;
  nsec %= 1000000000;
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(nsec)};
}

std::string Ros1Name(const std::string& type) {
  const size_t pos = type.find("/msg/");
  return pos == std::string::npos ? type : type.substr(0, pos) + "/" + type.substr(pos + 5);
}

std::string Ros2Name(const std::string& type) {
  if (type.find("/msg/") != std::string::npos) return type;
  const size_t slash = type.find('/');
  return slash == std::string::npos ? type : type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

std::optional<std::string> MessageDefinition(const std::string& type) {
  const std::string name = Ros2Name(type);
  if (Table().count(name) == 0) return std::nullopt;
  std::set<std::string> seen;
  std::string out;
  AppendDefinition(name, &seen, &out);
  return out;
}

std::optional<std::string> TypeHash(const std::string& type) {
  const std::string name = Ros2Name(type);
  if (Table().count(name) == 0) return std::nullopt;
  std::set<std::string> references;  // Sorted by name, as rosidl sorts them.
  CollectReferences(name, &references);
  std::string json =
      "{\"type_description\": " + IndividualDescription(name) + ", \"referenced_type_descriptions\": [";
  bool first = true;
  for (const std::string& r : references) {
    json += (first ? "" : ", ") + IndividualDescription(r);
    first = false;
  }
  json += "]}";
  return "RIHS01_" + Sha256Hex(json);
}

std::vector<std::string> KnownTypes() {
  std::vector<std::string> out;
  for (const auto& [name, fields] : Table()) out.push_back(name);
  return out;
}

}  // namespace twintag::rosmsg
