#pragma once
// `twintag export rosbag`: a dataset as a ROS 1 bag under the usual names, so
// a recording plays into any ROS tool (RViz, the twintag node):
//   /scan                          sensor_msgs/LaserScan, frame laser
//   /odom, /tf                     nav_msgs/Odometry and tf odom -> base_link
//   /tf_static                     base_link -> laser, base_link -> camera (latched)
//   /camera/image_raw              sensor_msgs/Image (or .../compressed, CompressedImage)
//   /camera/camera_info            sensor_msgs/CameraInfo, one per image
//   /ground_truth                  nav_msgs/Odometry in map (datasets with groundtruth.tum)
// Header stamps are the dataset's times.

#include <string>
#include <vector>

namespace twintag::rosbag_io {

enum class BagCompression { kNone, kLz4, kBz2 };

struct RosbagExportOptions {
  bool compressed_images = false;  // The image files as recorded (PNG/JPEG bytes), not decoded.
  BagCompression compression = BagCompression::kNone;
  bool overwrite = false;
  bool progress = true;
};

struct RosbagExportSummary {
  struct Topic {
    std::string topic, type;
    long messages = 0;
  };
  std::vector<Topic> topics;
  double start_s = 0.0, end_s = 0.0;
  long bytes = 0;
};

// Throws InputError for an unreadable dataset, JobError when the bag cannot be
// written; the bag appears only when complete.
RosbagExportSummary ExportRosbag(const std::string& dataset_dir, const std::string& bag_path,
                                 const RosbagExportOptions& options);

}  // namespace twintag::rosbag_io
