#pragma once
// `twintag import rosbag`: a ROS 1 bag (Debian's librosbag, in builds with
// ROS 1) or a ROS 2 recording (a rosbag2 folder, a .mcap or a .db3; no ROS
// needed) to a twintag dataset: LaserScan -> scans.csv, Odometry or the tf
// chain odom -> base -> odom.csv, /tf_static -> the laser and camera mounts,
// Image / CompressedImage -> images/, CameraInfo -> camera.yaml. The format
// is found from the content. See docs/formats.md ("ROS bags").

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/pose2.h"

namespace twintag::rosbag_io {

struct RosbagImportOptions {
  // Empty: found by type when the bag has exactly one topic of it.
  std::string scan_topic;
  std::string odom_topic;   // nav_msgs/Odometry; empty and none in the bag: the tf chain.
  std::string image_topic;  // sensor_msgs/Image or CompressedImage.
  std::string camera_info_topic;
  bool no_images = false;  // Ignore every camera topic.
  // nav_msgs/Odometry of the true pose (a simulator's, a motion-capture
  // system's) -> groundtruth.tum. Empty: /ground_truth if the bag has it.
  std::string groundtruth_topic;

  // Odometry from tf (odom_frame -> base_frame) instead of an Odometry topic
  // when set, or when the bag has no Odometry topic.
  std::string odom_frame;  // Default "odom".
  std::string base_frame;  // Default: the Odometry's child_frame_id, else "base_link".

  // Mounts given by hand instead of from tf.
  std::optional<Pose2> base_from_laser;
  std::optional<double> laser_height_m;  // Default: the tf mount's z, else 0.3.
  std::optional<Eigen::Isometry3d> base_from_camera;
  std::string camera_yaml;  // Intrinsics instead of CameraInfo.

  std::string tag_family = "tag36h11";  // Written only with tag_size_m.
  double tag_size_m = 0.0;              // > 0: the dataset gets a tags block.

  std::string name;  // Default: the bag's file name.
  bool overwrite = false;
  bool progress = true;
  int threads = 0;  // Image writers; 0 = all cores.

  std::string Check() const;  // Empty if valid.
};

// What the bag held and what became of it.
struct BagTopic {
  std::string topic;
  std::string type;
  long messages = 0;
  std::string use;  // "scans", "odometry", "tf", "images", ..., or why it was skipped.
};

struct RosbagImportSummary {
  std::string format;  // "ROS 1 bag", "rosbag2 (mcap, 1 file)", ...
  std::vector<BagTopic> topics;
  std::string scan_topic, odom_source, image_topic, camera_info_topic, groundtruth_topic;
  std::string base_frame, laser_frame, camera_frame;

  int scans = 0;
  int beams = 0;
  double angle_min_rad = 0.0, angle_increment_rad = 0.0, angle_max_declared_rad = 0.0;
  double range_min_m = 0.0, range_max_m = 0.0;
  bool beam_grid_merged = false;  // angle_min changed and the scans were placed on one grid.
  long no_return_readings = 0;    // +Inf, or at / beyond range_max (a driver's no-return code).
  long invalid_readings = 0;      // NaN, -Inf, 0, below range_min.
  int out_of_order_scans = 0;     // Header stamps earlier than the previous scan's.
  int zero_stamps = 0;            // Messages without a header stamp: the bag time was used.

  int odometry_samples = 0;
  int odometry_lookup_failures = 0;  // tf chain: stamps the buffer could not interpolate.
  int groundtruth_samples = 0;
  int images = 0;
  std::string image_encoding;  // e.g. "mono8", "bgr8", "jpeg".
  Pose2 base_from_laser;
  std::string laser_mount_source;   // "tf", "flag"
  std::string camera_mount_source;  // "tf", "flag", "" without a camera
  double duration_s = 0.0;
  std::vector<std::string> warnings;
};

// Throws InputError naming the bag and the topic or field on bad input,
// JobError on write failures; the dataset folder appears only when complete.
RosbagImportSummary ImportRosbag(const std::string& bag_path, const std::string& out_dir,
                                 const RosbagImportOptions& options);

}  // namespace twintag::rosbag_io
