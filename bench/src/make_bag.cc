// Writes a synthetic robot recording as a ROS 1 bag, for bench/rosbag: a
// 541-beam LaserScan at 12.5 Hz, Odometry + tf at 50 Hz, /tf_static, and
// 1280 x 720 images with CameraInfo at a given rate (raw mono8, or JPEG).
// Usage: make_bag OUT.bag SECONDS IMAGE_HZ raw|jpeg

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

namespace {

geometry_msgs::TransformStamped Transform(double x, double y, double z, double qx, double qy, double qz,
                                          double qw, const char* parent, const char* child, double t) {
  geometry_msgs::TransformStamped out;
  out.header.stamp = ros::Time(t);
  out.header.frame_id = parent;
  out.child_frame_id = child;
  out.transform.translation.x = x;
  out.transform.translation.y = y;
  out.transform.translation.z = z;
  out.transform.rotation.x = qx;
  out.transform.rotation.y = qy;
  out.transform.rotation.z = qz;
  out.transform.rotation.w = qw;
  return out;
}

// A factory-like frame: smooth shading, edges, texture and sensor noise, so
// PNG and JPEG work as hard as on a real image.
cv::Mat Frame(int k, std::mt19937* rng) {
  cv::Mat image(720, 1280, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c)
      image.at<uint8_t>(r, c) = static_cast<uint8_t>(60 + (r + c + 4 * k) % 120);
  }
  std::uniform_int_distribution<int> x(0, 1200), y(0, 650), v(0, 255);
  for (int i = 0; i < 40; ++i)
    cv::rectangle(image, cv::Rect(x(*rng), y(*rng), 80, 70), cv::Scalar(v(*rng)), cv::FILLED);
  cv::Mat noise(image.size(), CV_8UC1);
  cv::randn(noise, 0, 4);
  return image + noise;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: make_bag OUT.bag SECONDS IMAGE_HZ raw|jpeg\n");
    return 2;
  }
  const double seconds = std::atof(argv[2]), image_hz = std::atof(argv[3]);
  const bool jpeg = std::string(argv[4]) == "jpeg";
  const double t0 = 1700000000.0;
  rosbag::Bag bag(argv[1], rosbag::bagmode::Write);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(Transform(0.2, 0, 0.3, 0, 0, 0, 1, "base_link", "laser", t0));
  statics.transforms.push_back(Transform(0.15, 0, 0.45, 0.5, -0.5, 0.5, -0.5, "base_link", "camera", t0));
  bag.write("/tf_static", ros::Time(t0), statics);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  const int ticks = static_cast<int>(seconds * 50);
  int images = 0;
  for (int k = 0; k < ticks; ++k) {
    const double t = t0 + k * 0.02, yaw = 0.1 * std::sin(0.05 * k * 0.02), x = 0.3 * k * 0.02;
    nav_msgs::Odometry odom;
    odom.header.stamp = ros::Time(t);
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.pose.pose.position.x = x;
    odom.pose.pose.orientation.z = std::sin(yaw / 2);
    odom.pose.pose.orientation.w = std::cos(yaw / 2);
    bag.write("/odom", ros::Time(t), odom);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(
        Transform(x, 0, 0, 0, 0, std::sin(yaw / 2), std::cos(yaw / 2), "odom", "base_link", t));
    bag.write("/tf", ros::Time(t), tf);
    if (k % 4 == 0) {  // 12.5 Hz
      sensor_msgs::LaserScan scan;
      scan.header.stamp = ros::Time(t);
      scan.header.frame_id = "laser";
      scan.angle_min = static_cast<float>(-3 * M_PI / 4);
      scan.angle_increment = static_cast<float>(M_PI / 360);
      scan.angle_max = static_cast<float>(3 * M_PI / 4);
      scan.range_min = 0.05f;
      scan.range_max = 30.0f;
      for (int i = 0; i < 541; ++i)
        scan.ranges.push_back(i % 97 == 0 ? 30.0f : 3.0f + std::sin(i * 0.05f) + noise(rng));
      bag.write("/scan", ros::Time(t), scan);
    }
    if (t - t0 >= images / image_hz) {
      const cv::Mat frame = Frame(images++, &rng);
      if (jpeg) {
        sensor_msgs::CompressedImage m;
        m.header.stamp = ros::Time(t);
        m.header.frame_id = "camera";
        m.format = "mono8; jpeg compressed mono8";
        cv::imencode(".jpg", frame, m.data, {cv::IMWRITE_JPEG_QUALITY, 90});
        bag.write("/camera/image_raw/compressed", ros::Time(t), m);
      } else {
        sensor_msgs::Image m;
        m.header.stamp = ros::Time(t);
        m.header.frame_id = "camera";
        m.width = 1280;
        m.height = 720;
        m.encoding = "mono8";
        m.step = 1280;
        m.data.assign(frame.data, frame.data + 1280 * 720);
        bag.write("/camera/image_raw", ros::Time(t), m);
      }
      sensor_msgs::CameraInfo info;
      info.header = sensor_msgs::CameraInfo::_header_type();
      info.header.stamp = ros::Time(t);
      info.header.frame_id = "camera";
      info.width = 1280;
      info.height = 720;
      info.distortion_model = "plumb_bob";
      info.D = {0.09, -0.2, 0.0008, -0.0005, 0.08};
      info.K = {906.79, 0, 639.5, 0, 906.79, 359.5, 0, 0, 1};
      info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      info.P = {906.79, 0, 639.5, 0, 0, 906.79, 359.5, 0, 0, 0, 1, 0};
      bag.write("/camera/camera_info", ros::Time(t), info);
    }
  }
  bag.close();
  std::printf("%s: %.0f s, %d images (%s)\n", argv[1], seconds, images, jpeg ? "jpeg" : "raw mono8");
  return 0;
}
