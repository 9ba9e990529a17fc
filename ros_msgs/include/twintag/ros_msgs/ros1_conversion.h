#pragma once
// ROS 1 messages (Debian's ros_comm 1.15) <-> twintag::rosmsg's plain ones,
// field for field, so the ROS 1 bag path, the ROS 2 bag path and the nodes
// share every convention after this point. The only twintag header that
// names ROS 1 types; only ROS 1 modules include it.

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include "twintag/rosmsg/messages.h"

namespace twintag::ros_msgs {

rosmsg::Time FromRos1(const ros::Time& stamp);
rosmsg::Header FromRos1(const std_msgs::Header& header);
rosmsg::LaserScan FromRos1(const sensor_msgs::LaserScan& scan);
rosmsg::Image FromRos1(const sensor_msgs::Image& image);
rosmsg::CompressedImage FromRos1(const sensor_msgs::CompressedImage& image);
rosmsg::CameraInfo FromRos1(const sensor_msgs::CameraInfo& info);
rosmsg::Odometry FromRos1(const nav_msgs::Odometry& odometry);
rosmsg::TransformStamped FromRos1(const geometry_msgs::TransformStamped& transform);
rosmsg::TFMessage FromRos1(const tf2_msgs::TFMessage& tf);

ros::Time ToRos1(const rosmsg::Time& stamp);
std_msgs::Header ToRos1(const rosmsg::Header& header);
sensor_msgs::LaserScan ToRos1(const rosmsg::LaserScan& scan);
sensor_msgs::Image ToRos1(const rosmsg::Image& image);
sensor_msgs::CompressedImage ToRos1(const rosmsg::CompressedImage& image);
sensor_msgs::CameraInfo ToRos1(const rosmsg::CameraInfo& info);
nav_msgs::Odometry ToRos1(const rosmsg::Odometry& odometry);
geometry_msgs::TransformStamped ToRos1(const rosmsg::TransformStamped& transform);
tf2_msgs::TFMessage ToRos1(const rosmsg::TFMessage& tf);

}  // namespace twintag::ros_msgs
