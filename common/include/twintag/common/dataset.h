#pragma once
// The twintag-dataset folder (version 1): dataset.yaml, odom.csv, scans.csv,
// images.csv, camera.yaml and optionally groundtruth.tum. See docs/formats.md.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/errors.h"
#include "twintag/common/pose2.h"
#include "twintag/common/trajectory.h"

namespace twintag {

inline constexpr const char* kDatasetFormat = "twintag-dataset";
inline constexpr int kDatasetVersion = 1;

enum class DriveType { kOmni, kDiff };
const char* DriveTypeName(DriveType drive);

struct LaserSpec {
  Pose2 base_from_laser;
  double height_m = 0.2;  // Scan plane above the floor.
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  int beams = 0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;

  double BearingOf(int beam) const { return angle_min_rad + beam * angle_increment_rad; }
  std::string Validate() const;  // Empty if valid.
};

struct CameraMount {
  std::string intrinsics_file = "camera.yaml";  // Relative to the dataset folder.
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
};

struct TagSpec {
  std::string family = "tag36h11";
  double size_m = 0.16;  // Outer edge of the black square.
};

struct DatasetInfo {
  std::string name;
  DriveType drive = DriveType::kDiff;
  LaserSpec laser;
  std::optional<CameraMount> camera;
  std::optional<TagSpec> tags;
};

struct OdomSample {
  double t = 0.0;
  Pose2 odom_from_base;
};

struct Scan {
  double t = 0.0;
  std::vector<float> ranges_m;  // inf = no return, nan = invalid reading.
};

struct ImageRecord {
  double t = 0.0;
  std::string file;  // Relative to the dataset folder.
};

class ConfigNode;
// A pose written as [x, y, z, qx, qy, qz, qw] under `key` (the dataset's
// base_from_camera); InputError naming the key for a zero quaternion.
Eigen::Isometry3d ReadPose3(const ConfigNode& node, const std::string& key);

// Readers throw InputError naming the file, line and field.
DatasetInfo ReadDatasetInfo(const std::string& dataset_yaml_path);
std::vector<OdomSample> ReadOdometry(const std::string& path);
std::vector<Scan> ReadScans(const std::string& path, int expected_beams);
// With `check_files`, every listed image must exist below `dataset_dir`.
std::vector<ImageRecord> ReadImageIndex(const std::string& path, const std::string& dataset_dir,
                                        bool check_files);

// Writers are atomic per file.
void WriteDatasetInfo(const std::string& path, const DatasetInfo& info);
void WriteOdometry(const std::string& path, const std::vector<OdomSample>& odometry);
void WriteScans(const std::string& path, const std::vector<Scan>& scans, int beams);
void WriteImageIndex(const std::string& path, const std::vector<ImageRecord>& images);

// A whole dataset in memory, every file validated against dataset.yaml.
struct Dataset {
  std::string directory;
  DatasetInfo info;
  std::vector<OdomSample> odometry;
  std::vector<Scan> scans;
  std::vector<ImageRecord> images;    // Empty without a camera.
  std::optional<CameraModel> camera;  // Present with a camera block.
  std::optional<std::vector<TimedPose3>> groundtruth;
  // Why a groundtruth.tum that is there was not read (empty if it was, or is
  // absent): ground truth only scores a job, so it never stops one.
  std::string groundtruth_error;
  // Optional scan_odom.csv: the odometry logged with each scan, row for row
  // with scans.csv (imported logs whose scan timestamps are unreliable).
  std::optional<std::vector<OdomSample>> scan_odometry;

  static Dataset Load(const std::string& directory);
  std::string PathOf(const std::string& relative) const;
};

}  // namespace twintag
