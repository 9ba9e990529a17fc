#include "twintag/live/node_params.h"

namespace twintag::live {

std::string NodeParams::Check() const {
  if (const std::string why = amcl.Check(); !why.empty()) return why;
  if (const std::string why = live.Check(); !why.empty()) return why;
  if (const std::string why = detector.Check(); !why.empty()) return "tag detector: " + why;
  if (const std::string why = fix.Check(); !why.empty()) return "tag fix: " + why;
  if (const std::string why = measurement.Check(); !why.empty()) return "tag measurement: " + why;
  if (!use_map_topic && map_yaml.empty()) return "map_yaml is required unless use_map_topic is true";
  if (image_transport != "raw" && image_transport != "compressed")
    return "image_transport must be raw or compressed, not " + image_transport;
  if (!(transform_tolerance >= 0.0)) return "transform_tolerance must be >= 0";
  if (global_frame_id.empty() || odom_frame_id.empty() || base_frame_id.empty())
    return "frame ids must not be empty";
  return "";
}

}  // namespace twintag::live
