#pragma once
// The last pose of a running robot, kept across restarts (amcl's
// "save_pose_rate" without a parameter server): where it was in which map.
// A restart uses it only if the first scan agrees (live_localizer.h).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "twintag/common/pose2.h"
#include "twintag/mapping/occupancy_grid.h"

namespace twintag::live {

// Enough of a map to tell it from another one.
struct MapIdentity {
  int width = 0;
  int height = 0;
  double resolution_m = 0.0;
  Pose2 origin;

  static MapIdentity Of(const mapping::OccupancyGrid& grid);
  bool Matches(const MapIdentity& other) const;
};

struct SavedPose {
  double t = 0.0;  // Stamp of the scan it was estimated at.
  Pose2 map_from_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // x, y, yaw.
  MapIdentity map;
};

// Atomic: a crash mid-write leaves the previous file. Throws on I/O errors.
void WritePoseFile(const std::string& path, const SavedPose& pose);
// Throws InputError naming the file and field.
SavedPose ReadPoseFile(const std::string& path);

}  // namespace twintag::live
