#pragma once
// Everything a localizer node is configured with, without any middleware:
// the filter's parameters and the node's own (frames, files, the start-up
// policy, the tag detector). Every field a user can set is declared once, in
// param_table.h, which every reader (a nav2 amcl.yaml, ROS 1 `~` parameters,
// ROS 2 parameters) and every listing of the parameters comes from.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/pose2.h"
#include "twintag/live/live_localizer.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/tagdb/detector.h"

namespace twintag::live {

struct NodeParams {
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
  std::string params_file;              // ROS 1: a nav2 amcl.yaml read before the ~ parameters.
  LiveOptions live;
  std::optional<Pose2> initial_pose;  // initial_pose_x / _y / _a when set.
  uint64_t seed = 1;
  tagdb::DetectorOptions detector;
  localization::TagMeasurementModel measurement;
  localization::TagFixOptions fix;

  // Empty if valid, else the first field at fault and why.
  std::string Check() const;
};

}  // namespace twintag::live
