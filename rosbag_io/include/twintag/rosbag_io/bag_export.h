#pragma once
// `twintag export rosbag`: a dataset as a ROS 1 bag or a ROS 2 recording
// (a rosbag2 folder with metadata.yaml and one .mcap or .db3, as `ros2 bag
// play` on Humble or Jazzy plays it) under the usual names, so a recording
// plays into any ROS tool (RViz, the twintag node):
//   /scan                          sensor_msgs/LaserScan, frame laser
//   /odom, /tf                     nav_msgs/Odometry and tf odom -> base_link
//   /tf_static                     base_link -> laser, base_link -> camera (latched / transient local)
//   /camera/image_raw              sensor_msgs/Image (or .../compressed, CompressedImage)
//   /camera/camera_info            sensor_msgs/CameraInfo, one per image
//   /ground_truth                  nav_msgs/Odometry in map (datasets with groundtruth.tum)
// Header stamps are the dataset's times.

#include <string>
#include <vector>

namespace twintag::rosbag_io {

enum class BagFormat { kRos1, kMcap, kSqlite3 };
enum class BagCompression {
  kNone,
  kLz4,
  kBz2,
  kZstd
};  // ROS 1: none, lz4, bz2; MCAP chunks: none, zstd, lz4.
enum class BagDistro { kHumble, kJazzy };

struct RosbagExportOptions {
  BagFormat format = BagFormat::kRos1;
  BagDistro distro = BagDistro::kJazzy;  // ROS 2: metadata.yaml version, sqlite3 schema, type hashes.
  bool compressed_images = false;        // The image files as recorded (PNG/JPEG bytes), not decoded.
  BagCompression compression = BagCompression::kNone;  // MCAP: zstd unless given.
  bool compression_given = false;
  bool overwrite = false;
  bool progress = true;

  std::string Check() const;  // Empty if valid.
};

struct RosbagExportSummary {
  struct Topic {
    std::string topic, type;
    long messages = 0;
  };
  std::vector<Topic> topics;
  double start_s = 0.0, end_s = 0.0;
  long bytes = 0;
  std::vector<std::string> files;  // What was written (the bag, or the folder's files).
};

// Throws InputError for an unreadable dataset, JobError when the bag cannot be
// written; the bag (file or folder) appears only when complete.
RosbagExportSummary ExportRosbag(const std::string& dataset_dir, const std::string& bag_path,
                                 const RosbagExportOptions& options);

}  // namespace twintag::rosbag_io
