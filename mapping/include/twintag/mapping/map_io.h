#pragma once
// ROS map_server / nav2 map files: a YAML description plus a PGM image.

#include <optional>
#include <string>

#include "twintag/mapping/occupancy_grid.h"
#include "twintag/mapping/odometry_scale.h"

namespace twintag::mapping {

enum class MapMode { kTrinary, kScale, kRaw };

struct MapMetadata {
  std::string image;  // As written in the YAML, relative to the YAML's folder.
  double resolution_m = 0.05;
  Pose2 origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

// Reads map.yaml and its PGM (P5 or P2, maxval <= 255). Throws InputError
// naming the YAML key or the PGM problem.
OccupancyGrid ReadMap(const std::string& yaml_path, MapMetadata* metadata = nullptr);

// Writes `<stem>.yaml` and `<stem>.pgm` side by side, trinary (0 occupied,
// 254 free, 205 unknown), atomically. `yaml_path` must end in ".yaml".
void WriteMap(const std::string& yaml_path, const OccupancyGrid& grid);

// The map folder's odometry.yaml: the odometry's distance scale the map
// builder learnt on the recording (OdometryScale) and its noise about it,
// for the localizer to start from on the same robot.
struct OdometryCalibration {
  double distance_scale = 1.0;
  double calibrated_travel_m = 0.0;  // The travel the scans taught it over.
  OdometryNoise noise;               // Unknown (not written) on too few segments.
};
inline constexpr const char* kOdometryCalibrationFile = "odometry.yaml";
void WriteOdometryCalibration(const std::string& path, const OdometryCalibration& calibration);
// Throws InputError naming the file and key.
OdometryCalibration ReadOdometryCalibration(const std::string& path);

}  // namespace twintag::mapping
