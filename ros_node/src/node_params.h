#pragma once
// The node's ~ parameters: ROS 1 amcl's names (so an amcl launch file keeps
// working), twintag's own keys under their nav2-file names, and
// ~params_file for a nav2 amcl.yaml. Precedence: defaults < params_file <
// individual ~ parameters. An unknown ~ parameter is an error naming it;
// amcl parameters twintag has no use for are accepted and listed in
// docs/ros_node.md. Private.

#include <ros/node_handle.h>

#include <optional>
#include <string>
#include <vector>

#include "twintag/common/pose2.h"
#include "twintag/live/live_localizer.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/tagdb/detector.h"

namespace twintag::ros_node {

struct NodeConfig {
  localization::AmclParams amcl;
  std::string global_frame_id = "map";
  std::string odom_frame_id = "odom";
  std::string base_frame_id = "base_link";
  bool tf_broadcast = true;
  double transform_tolerance = 0.1;  // s the map -> odom stamp is set ahead (amcl).
  bool use_map_topic = false;
  bool first_map_only = false;
  std::string map_yaml;                 // Without use_map_topic: loaded and served.
  std::string tag_db;                   // Empty: LiDAR only.
  std::string image_transport = "raw";  // Or "compressed".
  live::LiveOptions live;
  std::optional<Pose2> initial_pose;  // initial_pose_x / _y / _a when set.
  uint64_t seed = 1;
  tagdb::DetectorOptions detector;
  localization::TagMeasurementModel measurement;
  localization::TagFixOptions fix;
  std::vector<std::string> ignored;  // amcl parameters given that twintag does not use.

  std::string Check() const;
};

// Throws std::runtime_error naming the parameter (and the file) at fault.
NodeConfig ReadNodeConfig(const ros::NodeHandle& private_nh);

}  // namespace twintag::ros_node
