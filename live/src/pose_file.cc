#include "twintag/live/pose_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::live {

namespace {

constexpr const char* kFormat = "twintag-pose 1";

double Number(const YAML::Node& node, const std::string& path, const std::string& field) {
  if (!node || !node.IsScalar()) throw InputError({path, 0, field}, "missing or not a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError({path, node.Mark().line + 1, field}, "not a number");
  }
  if (!std::isfinite(value)) throw InputError({path, node.Mark().line + 1, field}, "not finite");
  return value;
}

std::string Fixed(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

}  // namespace

MapIdentity MapIdentity::Of(const mapping::OccupancyGrid& grid) {
  return {grid.width(), grid.height(), grid.resolution(), grid.origin()};
}

bool MapIdentity::Matches(const MapIdentity& other) const {
  constexpr double kTolerance = 1e-6;  // The YAML round trip of a double.
  return width == other.width && height == other.height &&
         std::abs(resolution_m - other.resolution_m) < kTolerance &&
         std::abs(origin.x - other.origin.x) < kTolerance &&
         std::abs(origin.y - other.origin.y) < kTolerance &&
         std::abs(origin.yaw - other.origin.yaw) < kTolerance;
}

void WritePoseFile(const std::string& path, const SavedPose& pose) {
  std::ostringstream out;
  out << "format: " << kFormat << "\n"
      << "t: " << Fixed(pose.t) << "\n"
      << "x: " << Fixed(pose.map_from_base.x) << "\n"
      << "y: " << Fixed(pose.map_from_base.y) << "\n"
      << "yaw: " << Fixed(pose.map_from_base.yaw) << "\n"
      << "covariance: [";
  for (int i = 0; i < 9; ++i) out << (i ? ", " : "") << Fixed(pose.covariance(i / 3, i % 3));
  out << "]\n"
      << "map: {width: " << pose.map.width << ", height: " << pose.map.height
      << ", resolution: " << Fixed(pose.map.resolution_m) << ", origin: [" << Fixed(pose.map.origin.x) << ", "
      << Fixed(pose.map.origin.y) << ", " << Fixed(pose.map.origin.yaw) << "]}\n";
  WriteStringAtomically(path, out.str());
}

SavedPose ReadPoseFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError({path, 0, ""}, "cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError({path, e.mark.line + 1, ""}, e.msg);
  }
  if (!root.IsMap()) throw InputError({path, 0, ""}, "not a pose file (expected a YAML map)");
  if (!root["format"] || root["format"].as<std::string>("") != kFormat)
    throw InputError({path, 0, "format"}, std::string("expected '") + kFormat + "'");
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>("");
    if (key != "format" && key != "t" && key != "x" && key != "y" && key != "yaw" && key != "covariance" &&
        key != "map")
      throw InputError({path, entry.first.Mark().line + 1, key}, "unknown key");
  }
  SavedPose pose;
  pose.t = Number(root["t"], path, "t");
  pose.map_from_base =
      Pose2(Number(root["x"], path, "x"), Number(root["y"], path, "y"), Number(root["yaw"], path, "yaw"));
  const YAML::Node cov = root["covariance"];
  if (!cov || !cov.IsSequence() || cov.size() != 9)
    throw InputError({path, 0, "covariance"}, "expected 9 numbers (row-major 3x3: x, y, yaw)");
  for (int i = 0; i < 9; ++i) pose.covariance(i / 3, i % 3) = Number(cov[i], path, "covariance");
  if (pose.covariance(0, 0) < 0 || pose.covariance(1, 1) < 0 || pose.covariance(2, 2) < 0)
    throw InputError({path, 0, "covariance"}, "negative variance");
  const YAML::Node map = root["map"];
  if (!map || !map.IsMap()) throw InputError({path, 0, "map"}, "missing");
  pose.map.width = static_cast<int>(Number(map["width"], path, "map.width"));
  pose.map.height = static_cast<int>(Number(map["height"], path, "map.height"));
  pose.map.resolution_m = Number(map["resolution"], path, "map.resolution");
  const YAML::Node origin = map["origin"];
  if (!origin || !origin.IsSequence() || origin.size() != 3)
    throw InputError({path, 0, "map.origin"}, "expected [x, y, yaw]");
  pose.map.origin = Pose2(Number(origin[0], path, "map.origin"), Number(origin[1], path, "map.origin"),
                          Number(origin[2], path, "map.origin"));
  return pose;
}

}  // namespace twintag::live
