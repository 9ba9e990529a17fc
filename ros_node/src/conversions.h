#pragma once
// ROS 1 messages <-> the live localizer's types, for the node. Private.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>

#include <Eigen/Geometry>
#include <boost/array.hpp>
#include <string>

#include "twintag/common/dataset.h"
#include "twintag/common/pose2.h"
#include "twintag/mapping/occupancy_grid.h"

namespace twintag::ros_node {

Pose2 PoseFromMsg(const geometry_msgs::Pose& pose);
geometry_msgs::Pose PoseToMsg(const Pose2& pose);
Eigen::Isometry3d IsometryFromMsg(const geometry_msgs::Transform& transform);
geometry_msgs::Transform TransformToMsg(const Pose2& pose);

// x, y, yaw of a ROS 6x6 (x, y, z, roll, pitch, yaw) covariance, and back
// (z, roll and pitch left 0, as amcl does).
Eigen::Matrix3d CovarianceFromMsg(const boost::array<double, 36>& covariance);
boost::array<double, 36> CovarianceToMsg(const Eigen::Matrix3d& covariance);

// The scan in the dataset's conventions (REP 117, no-return codes; the
// same as `twintag import rosbag`). `base_from_laser` is the mount from tf;
// a laser mounted upside down (its z axis pointing down) has its beam order
// reversed so bearings are counter-clockwise about the base's up axis.
// Returns the reason it cannot be used, or "".
std::string ScanFromMsg(const sensor_msgs::LaserScan& message, const Eigen::Isometry3d& base_from_laser,
                        LaserSpec* laser, Scan* scan, long* invalid_readings);

void GridToMsg(const mapping::OccupancyGrid& grid, nav_msgs::OccupancyGrid* message);
// Throws std::invalid_argument with the field that is wrong.
mapping::OccupancyGrid GridFromMsg(const nav_msgs::OccupancyGrid& message);

}  // namespace twintag::ros_node
