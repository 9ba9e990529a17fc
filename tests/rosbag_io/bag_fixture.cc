#include "bag_fixture.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>

namespace twintag::testing {

namespace {

geometry_msgs::Quaternion Yaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

geometry_msgs::TransformStamped Transform(const Eigen::Isometry3d& pose, const std::string& parent,
                                          const std::string& child, double t) {
  geometry_msgs::TransformStamped out;
  out.header.stamp = ros::Time(t);
  out.header.frame_id = parent;
  out.child_frame_id = child;
  out.transform.translation.x = pose.translation().x();
  out.transform.translation.y = pose.translation().y();
  out.transform.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.linear());
  out.transform.rotation.x = q.x();
  out.transform.rotation.y = q.y();
  out.transform.rotation.z = q.z();
  out.transform.rotation.w = q.w();
  return out;
}

void WriteImage(rosbag::Bag& bag, const SyntheticBag& spec, int i, double t) {
  cv::Mat pixels(48, 64, spec.image_encoding == "mono16" ? CV_16UC1 : CV_8UC1);
  for (int r = 0; r < pixels.rows; ++r) {
    for (int c = 0; c < pixels.cols; ++c) {
      if (pixels.depth() == CV_16U) pixels.at<uint16_t>(r, c) = static_cast<uint16_t>(1000 * i + 37 * r + c);
      else pixels.at<uint8_t>(r, c) = static_cast<uint8_t>(3 * r + c + i);
    }
  }
  if (spec.compressed_images) {
    sensor_msgs::CompressedImage m;
    m.header.stamp = ros::Time(t);
    m.header.frame_id = "camera";
    m.format = "mono8; png compressed mono8";
    cv::imencode(".png", pixels, m.data);
    bag.write("/camera/image_raw/compressed", ros::Time(t), m);
  } else {
    sensor_msgs::Image m;
    m.header.stamp = ros::Time(t);
    m.header.frame_id = "camera";
    m.width = 64;
    m.height = 48;
    m.encoding = spec.image_encoding;
    m.step = static_cast<uint32_t>(64 * pixels.elemSize());
    m.data.assign(pixels.data, pixels.data + m.step * 48);
    bag.write("/camera/image_raw", ros::Time(t), m);
  }
  if (spec.camera_info) {
    sensor_msgs::CameraInfo info;
    info.header.stamp = ros::Time(t);
    info.header.frame_id = "camera";
    info.width = 64;
    info.height = 48;
    info.distortion_model = spec.distortion_model;
    info.D = {0.01, -0.02, 0.0, 0.0, 0.0};
    if (spec.distortion_model == "rational_polynomial") info.D = {0.01, -0.02, 0, 0, 0, 0.1, 0, 0};
    info.K = {50.0, 0.0, 31.5, 0.0, 50.0, 23.5, 0.0, 0.0, 1.0};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {50.0, 0.0, 31.5, 0.0, 0.0, 50.0, 23.5, 0.0, 0.0, 0.0, 1.0, 0.0};
    bag.write("/camera/camera_info", ros::Time(t), info);
  }
}

}  // namespace

void WriteSyntheticBag(const std::string& path, const SyntheticBag& spec) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (spec.tf_static) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(Transform(spec.base_from_laser, "base_link", spec.tf_laser_frame, spec.t0));
    Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
    base_from_camera.translation() = Eigen::Vector3d(0.15, 0.0, 0.45);
    base_from_camera.linear() = Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5).toRotationMatrix();  // Optical, looking forward.
    tf.transforms.push_back(Transform(base_from_camera, "base_link", "camera", spec.t0));
    bag.write("/tf_static", ros::Time(spec.t0), tf);
  }
  const double dt = 1.0 / spec.scan_rate_hz;
  for (int k = 0; k < spec.scans; ++k) {
    const double t = spec.t0 + k * dt;
    const Eigen::Isometry3d odom_from_base =
        Eigen::Translation3d(spec.X(t), 0.0, 0.0) * Eigen::AngleAxisd(spec.Yaw(t), Eigen::Vector3d::UnitZ());
    if (spec.odometry_topic) {
      nav_msgs::Odometry odom;
      odom.header.stamp = ros::Time(t);
      odom.header.frame_id = "odom";
      odom.child_frame_id = "base_link";
      odom.pose.pose.position.x = spec.X(t);
      odom.pose.pose.orientation = Yaw(spec.Yaw(t));
      bag.write("/odom", ros::Time(t), odom);
    }
    if (spec.odometry_tf) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Transform(odom_from_base, "odom", "base_link", t));
      bag.write("/tf", ros::Time(t), tf);
    }
    for (const std::string& topic : spec.scan_topics) {
      sensor_msgs::LaserScan scan;
      scan.header.stamp = ros::Time(t);
      scan.header.frame_id = spec.laser_frame;
      scan.angle_min = static_cast<float>(-M_PI / 2);
      scan.angle_increment = static_cast<float>(M_PI / (spec.beams - 1));
      scan.angle_max = static_cast<float>(M_PI / 2);
      scan.range_min = 0.1f;
      scan.range_max = 30.0f;
      for (int i = 0; i < spec.beams; ++i) scan.ranges.push_back(spec.Range(k, i));
      scan.ranges[0] = std::numeric_limits<float>::infinity();
      scan.ranges[1] = 30.0f;
      scan.ranges[2] = std::numeric_limits<float>::quiet_NaN();
      bag.write(topic, ros::Time(t), scan);
    }
    if (k < spec.images) WriteImage(bag, spec, k, t + 0.01);
  }
  bag.close();
}

}  // namespace twintag::testing
