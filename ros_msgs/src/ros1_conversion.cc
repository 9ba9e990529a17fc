#include "twintag/ros_msgs/ros1_conversion.h"

#include <algorithm>

namespace twintag::ros_msgs {

namespace {

rosmsg::Vector3 FromXyz(double x, double y, double z) { return {x, y, z}; }
rosmsg::Quaternion FromQ(const geometry_msgs::Quaternion& q) { return {q.x, q.y, q.z, q.w}; }
geometry_msgs::Quaternion ToQ(const rosmsg::Quaternion& q) {
  geometry_msgs::Quaternion out;
  out.x = q.x;
  out.y = q.y;
  out.z = q.z;
  out.w = q.w;
  return out;
}
rosmsg::Pose FromPose(const geometry_msgs::Pose& p) {
  return {FromXyz(p.position.x, p.position.y, p.position.z), FromQ(p.orientation)};
}
geometry_msgs::Pose ToPose(const rosmsg::Pose& p) {
  geometry_msgs::Pose out;
  out.position.x = p.position.x;
  out.position.y = p.position.y;
  out.position.z = p.position.z;
  out.orientation = ToQ(p.orientation);
  return out;
}
template <typename A, typename B>
void CopyArray(const A& from, B* to) {
  std::copy(from.begin(), from.end(), to->begin());
}

}  // namespace

rosmsg::Time FromRos1(const ros::Time& stamp) {
  return {static_cast<int32_t>(stamp.sec), static_cast<uint32_t>(stamp.nsec)};
}
rosmsg::Header FromRos1(const std_msgs::Header& header) { return {FromRos1(header.stamp), header.frame_id}; }

rosmsg::LaserScan FromRos1(const sensor_msgs::LaserScan& scan) {
  rosmsg::LaserScan out;
  out.header = FromRos1(scan.header);
  out.angle_min = scan.angle_min;
  out.angle_max = scan.angle_max;
  out.angle_increment = scan.angle_increment;
  out.time_increment = scan.time_increment;
  out.scan_time = scan.scan_time;
  out.range_min = scan.range_min;
  out.range_max = scan.range_max;
  out.ranges = scan.ranges;
  out.intensities = scan.intensities;
  return out;
}

rosmsg::Image FromRos1(const sensor_msgs::Image& image) {
  rosmsg::Image out;
  out.header = FromRos1(image.header);
  out.height = image.height;
  out.width = image.width;
  out.encoding = image.encoding;
  out.is_bigendian = image.is_bigendian;
  out.step = image.step;
  out.data = image.data;
  return out;
}

rosmsg::CompressedImage FromRos1(const sensor_msgs::CompressedImage& image) {
  return {FromRos1(image.header), image.format, image.data};
}

rosmsg::CameraInfo FromRos1(const sensor_msgs::CameraInfo& info) {
  rosmsg::CameraInfo out;
  out.header = FromRos1(info.header);
  out.height = info.height;
  out.width = info.width;
  out.distortion_model = info.distortion_model;
  out.d = info.D;
  CopyArray(info.K, &out.k);
  CopyArray(info.R, &out.r);
  CopyArray(info.P, &out.p);
  out.binning_x = info.binning_x;
  out.binning_y = info.binning_y;
  out.roi = {info.roi.x_offset, info.roi.y_offset, info.roi.height, info.roi.width,
             static_cast<bool>(info.roi.do_rectify)};
  return out;
}

rosmsg::Odometry FromRos1(const nav_msgs::Odometry& odometry) {
  rosmsg::Odometry out;
  out.header = FromRos1(odometry.header);
  out.child_frame_id = odometry.child_frame_id;
  out.pose.pose = FromPose(odometry.pose.pose);
  CopyArray(odometry.pose.covariance, &out.pose.covariance);
  const auto& t = odometry.twist.twist;
  out.twist.twist = {FromXyz(t.linear.x, t.linear.y, t.linear.z),
                     FromXyz(t.angular.x, t.angular.y, t.angular.z)};
  CopyArray(odometry.twist.covariance, &out.twist.covariance);
  return out;
}

rosmsg::TransformStamped FromRos1(const geometry_msgs::TransformStamped& transform) {
  rosmsg::TransformStamped out;
  out.header = FromRos1(transform.header);
  out.child_frame_id = transform.child_frame_id;
  const auto& t = transform.transform;
  out.transform = {FromXyz(t.translation.x, t.translation.y, t.translation.z), FromQ(t.rotation)};
  return out;
}

rosmsg::TFMessage FromRos1(const tf2_msgs::TFMessage& tf) {
  rosmsg::TFMessage out;
  out.transforms.reserve(tf.transforms.size());
  for (const auto& t : tf.transforms) out.transforms.push_back(FromRos1(t));
  return out;
}

ros::Time ToRos1(const rosmsg::Time& stamp) {
  return ros::Time(static_cast<uint32_t>(stamp.sec), stamp.nanosec);
}
std_msgs::Header ToRos1(const rosmsg::Header& header) {
  std_msgs::Header out;
  out.stamp = ToRos1(header.stamp);
  out.frame_id = header.frame_id;
  return out;
}

sensor_msgs::LaserScan ToRos1(const rosmsg::LaserScan& scan) {
  sensor_msgs::LaserScan out;
  out.header = ToRos1(scan.header);
  out.angle_min = scan.angle_min;
  out.angle_max = scan.angle_max;
  out.angle_increment = scan.angle_increment;
  out.time_increment = scan.time_increment;
  out.scan_time = scan.scan_time;
  out.range_min = scan.range_min;
  out.range_max = scan.range_max;
  out.ranges = scan.ranges;
  out.intensities = scan.intensities;
  return out;
}

sensor_msgs::Image ToRos1(const rosmsg::Image& image) {
  sensor_msgs::Image out;
  out.header = ToRos1(image.header);
  out.height = image.height;
  out.width = image.width;
  out.encoding = image.encoding;
  out.is_bigendian = image.is_bigendian;
  out.step = image.step;
  out.data = image.data;
  return out;
}

sensor_msgs::CompressedImage ToRos1(const rosmsg::CompressedImage& image) {
  sensor_msgs::CompressedImage out;
  out.header = ToRos1(image.header);
  out.format = image.format;
  out.data = image.data;
  return out;
}

sensor_msgs::CameraInfo ToRos1(const rosmsg::CameraInfo& info) {
  sensor_msgs::CameraInfo out;
  out.header = ToRos1(info.header);
  out.height = info.height;
  out.width = info.width;
  out.distortion_model = info.distortion_model;
  out.D = info.d;
  CopyArray(info.k, &out.K);
  CopyArray(info.r, &out.R);
  CopyArray(info.p, &out.P);
  out.binning_x = info.binning_x;
  out.binning_y = info.binning_y;
  out.roi.x_offset = info.roi.x_offset;
  out.roi.y_offset = info.roi.y_offset;
  out.roi.height = info.roi.height;
  out.roi.width = info.roi.width;
  out.roi.do_rectify = info.roi.do_rectify;
  return out;
}

nav_msgs::Odometry ToRos1(const rosmsg::Odometry& odometry) {
  nav_msgs::Odometry out;
  out.header = ToRos1(odometry.header);
  out.child_frame_id = odometry.child_frame_id;
  out.pose.pose = ToPose(odometry.pose.pose);
  CopyArray(odometry.pose.covariance, &out.pose.covariance);
  const auto& t = odometry.twist.twist;
  out.twist.twist.linear.x = t.linear.x;
  out.twist.twist.linear.y = t.linear.y;
  out.twist.twist.linear.z = t.linear.z;
  out.twist.twist.angular.x = t.angular.x;
  out.twist.twist.angular.y = t.angular.y;
  out.twist.twist.angular.z = t.angular.z;
  CopyArray(odometry.twist.covariance, &out.twist.covariance);
  return out;
}

geometry_msgs::TransformStamped ToRos1(const rosmsg::TransformStamped& transform) {
  geometry_msgs::TransformStamped out;
  out.header = ToRos1(transform.header);
  out.child_frame_id = transform.child_frame_id;
  out.transform.translation.x = transform.transform.translation.x;
  out.transform.translation.y = transform.transform.translation.y;
  out.transform.translation.z = transform.transform.translation.z;
  out.transform.rotation = ToQ(transform.transform.rotation);
  return out;
}

tf2_msgs::TFMessage ToRos1(const rosmsg::TFMessage& tf) {
  tf2_msgs::TFMessage out;
  for (const auto& t : tf.transforms) out.transforms.push_back(ToRos1(t));
  return out;
}

}  // namespace twintag::ros_msgs
