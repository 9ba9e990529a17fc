#pragma once
// The node's ~ parameters, read by the one parameter table
// (live/param_table.h): ROS 1 amcl's names (so an amcl launch file keeps
// working), twintag's own keys under their nav2-file names, and
// ~params_file for a nav2 amcl.yaml. Precedence: defaults < params_file <
// individual ~ parameters. An unknown ~ parameter is an error naming it;
// amcl parameters twintag has no use for are accepted and listed in
// docs/parameters.md. Private.

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "twintag/live/node_params.h"

namespace twintag::ros_node {

struct NodeConfig : live::NodeParams {
  std::vector<std::string> ignored;  // amcl parameters given that twintag does not use.
};

// Throws std::runtime_error naming the parameter (and the file) at fault.
NodeConfig ReadNodeConfig(const ros::NodeHandle& private_nh);

}  // namespace twintag::ros_node
