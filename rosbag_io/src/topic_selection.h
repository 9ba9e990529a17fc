#pragma once
// Which bag topic feeds which part of the dataset: by flag, else by type when
// the bag has exactly one topic of it. No ROS types.

#include <string>
#include <vector>

#include "twintag/rosbag_io/bag_import.h"

namespace twintag::rosbag_io {

inline constexpr const char* kLaserScanType = "sensor_msgs/LaserScan";
inline constexpr const char* kOdometryType = "nav_msgs/Odometry";
inline constexpr const char* kImageType = "sensor_msgs/Image";
inline constexpr const char* kCompressedImageType = "sensor_msgs/CompressedImage";
inline constexpr const char* kCameraInfoType = "sensor_msgs/CameraInfo";
// What `twintag export rosbag` names the simulator's truth.
inline constexpr const char* kDefaultGroundTruthTopic = "/ground_truth";

bool IsTfType(const std::string& type);  // tf2_msgs/TFMessage or the older tf/tfMessage.

struct TopicChoice {
  std::string scan;
  std::string odometry;     // Empty: odometry from the tf chain.
  std::string groundtruth;  // Empty: none.
  std::string image;        // Empty: no camera.
  bool image_compressed = false;
  std::string camera_info;      // May be empty with options.camera_yaml.
  std::vector<std::string> tf;  // /tf and /tf_static as present.
};

// Throws InputError naming the bag (and listing the candidates) when a flag
// names a missing or mistyped topic, when a kind is missing, or ambiguous.
TopicChoice ChooseTopics(const std::vector<BagTopic>& topics, const RosbagImportOptions& options,
                         const std::string& bag);

}  // namespace twintag::rosbag_io
