#include "twintag/live/pose_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/errors.h"

namespace twintag::live {

namespace {

constexpr const char* kFormat = "twintag-pose 1";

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
  const ConfigNode root = ConfigNode::LoadFile(path);  // InputError names the file and line.
  if (!root.IsMap()) root.Fail("", "not a pose file (expected a YAML map)");
  if (root.GetString("format") != kFormat) root.Fail("format", std::string("expected '") + kFormat + "'");
  SavedPose pose;
  pose.t = root.GetDouble("t");
  pose.map_from_base = Pose2(root.GetDouble("x"), root.GetDouble("y"), root.GetDouble("yaw"));
  const std::vector<double> cov = root.GetDoubles("covariance", 9);  // Row-major 3x3: x, y, yaw.
  for (int i = 0; i < 9; ++i) pose.covariance(i / 3, i % 3) = cov[i];
  if (!pose.covariance.allFinite() || pose.covariance(0, 0) < 0 || pose.covariance(1, 1) < 0 ||
      pose.covariance(2, 2) < 0)
    root.Fail("covariance", "not finite, or a negative variance");
  const ConfigNode map = root.Child("map");
  pose.map.width = map.GetInt("width");
  pose.map.height = map.GetInt("height");
  pose.map.resolution_m = map.GetDouble("resolution");
  const std::vector<double> origin = map.GetDoubles("origin", 3);
  pose.map.origin = Pose2(origin[0], origin[1], origin[2]);
  map.CheckAllKeysUsed();
  root.CheckAllKeysUsed();
  if (!std::isfinite(pose.t) || !std::isfinite(pose.map_from_base.x) ||
      !std::isfinite(pose.map_from_base.y) || !std::isfinite(pose.map_from_base.yaw))
    root.Fail("", "the pose is not finite");
  return pose;
}

}  // namespace twintag::live
