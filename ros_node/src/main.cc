// twintag_localizer: a ROS 1 node that replaces amcl (docs/ros_node.md).
#include <ros/ros.h>

#include <cstdio>
#include <exception>

#include "localizer_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "amcl");  // amcl's name: launch files, remaps and ~ parameters keep working.
  try {
    twintag::ros_node::LocalizerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.Spin();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twintag_localizer: %s\n", e.what());
    return 1;
  }
  return 0;
}
