#include "dataset_messages.h"

#include <algorithm>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/errors.h"
#include "twintag/rosmsg/camera_info_conversion.h"
#include "twintag/rosmsg/image_conversion.h"

namespace twintag::rosbag_io {

using namespace twintag::rosmsg;  // NOLINT: the message conversions, one owner.

namespace {

constexpr const char* kOdomFrame = "odom";
constexpr const char* kBaseFrame = "base_link";
constexpr const char* kLaserFrame = "laser";
constexpr const char* kCameraFrame = "camera";
constexpr const char* kMapFrame = "map";

Header MakeHeader(double t, const std::string& frame) { return {Time::FromSeconds(t), frame}; }

Quaternion ToQuaternion(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

TransformStamped ToTransform(const Eigen::Isometry3d& parent_from_child, const std::string& parent,
                             const std::string& child, double t) {
  TransformStamped out;
  out.header = MakeHeader(t, parent);
  out.child_frame_id = child;
  const Eigen::Vector3d p = parent_from_child.translation();
  out.transform.translation = {p.x(), p.y(), p.z()};
  out.transform.rotation = ToQuaternion(Eigen::Quaterniond(parent_from_child.linear()));
  return out;
}

Odometry ToOdometry(const Eigen::Isometry3d& frame_from_base, const std::string& frame, double t) {
  Odometry out;
  out.header = MakeHeader(t, frame);
  out.child_frame_id = kBaseFrame;
  const Eigen::Vector3d p = frame_from_base.translation();
  out.pose.pose.position = {p.x(), p.y(), p.z()};
  out.pose.pose.orientation = ToQuaternion(Eigen::Quaterniond(frame_from_base.linear()));
  return out;
}

// Velocities in the base frame from neighbouring samples (nav_msgs/Odometry's
// twist is in child_frame_id).
void SetTwist(const std::vector<OdomSample>& odometry, size_t i, Odometry* message) {
  if (odometry.size() < 2) return;
  const size_t a = i == 0 ? 0 : i - 1, b = i == 0 ? 1 : i;
  const double dt = odometry[b].t - odometry[a].t;
  if (!(dt > 0.0)) return;
  const Pose2 delta = odometry[a].odom_from_base.inverse() * odometry[b].odom_from_base;
  message->twist.twist.linear.x = delta.x / dt;
  message->twist.twist.linear.y = delta.y / dt;
  message->twist.twist.angular.z = delta.yaw / dt;
}

LaserScan ToLaserScan(const Scan& scan, const LaserSpec& laser, float scan_time) {
  LaserScan out;
  out.header = MakeHeader(scan.t, kLaserFrame);
  out.angle_min = static_cast<float>(laser.angle_min_rad);
  out.angle_increment = static_cast<float>(laser.angle_increment_rad);
  out.angle_max = static_cast<float>(laser.angle_min_rad + laser.angle_increment_rad * (laser.beams - 1));
  out.time_increment = 0.0f;  // A dataset scan is taken at one instant.
  out.scan_time = scan_time;
  out.range_min = static_cast<float>(laser.range_min_m);
  out.range_max = static_cast<float>(laser.range_max_m);
  out.ranges = scan.ranges_m;  // inf (no return) and nan (invalid) are REP 117's own.
  return out;
}

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot open file");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Channels from the PNG IHDR colour type or the JPEG frame header, without decoding.
int ChannelsOf(const std::vector<uint8_t>& data, CompressedFormat format) {
  if (format == CompressedFormat::kPng && data.size() > 25) return (data[25] == 0 || data[25] == 4) ? 1 : 3;
  for (size_t i = 2; format == CompressedFormat::kJpeg && i + 9 < data.size();) {
    if (data[i] != 0xFF) break;
    const uint8_t marker = data[i + 1];
    const size_t length = (static_cast<size_t>(data[i + 2]) << 8) | data[i + 3];
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      return data[i + 9] == 1 ? 1 : 3;
    }
    i += 2 + length;
  }
  const cv::Mat decoded = cv::imdecode(data, cv::IMREAD_UNCHANGED);
  return decoded.channels() == 1 ? 1 : 3;
}

float MedianScanPeriod(const std::vector<Scan>& scans) {
  std::vector<double> periods;
  for (size_t i = 1; i < scans.size(); ++i) periods.push_back(scans[i].t - scans[i - 1].t);
  if (periods.empty()) return 0.0f;
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  return static_cast<float>(periods[periods.size() / 2]);
}

}  // namespace

DatasetMessages::DatasetMessages(const Dataset& d, const std::string& dataset_dir, bool compressed_images)
    : d_(d), compressed_images_(compressed_images) {
  topics_ = {{"/tf_static", "tf2_msgs/msg/TFMessage", true},
             {"/odom", "nav_msgs/msg/Odometry", false},
             {"/tf", "tf2_msgs/msg/TFMessage", false},
             {"/scan", "sensor_msgs/msg/LaserScan", false}};
  if (!d.images.empty() && d.camera) {
    if (compressed_images) {
      topics_.push_back({"/camera/image_raw/compressed", "sensor_msgs/msg/CompressedImage", false});
    } else {
      topics_.push_back({"/camera/image_raw", "sensor_msgs/msg/Image", false});
    }
    topics_.push_back({"/camera/camera_info", "sensor_msgs/msg/CameraInfo", false});
  }
  if (d.groundtruth) topics_.push_back({"/ground_truth", "nav_msgs/msg/Odometry", false});

  for (size_t i = 0; i < d.odometry.size(); ++i) events_.push_back({d.odometry[i].t, 0, i});
  for (size_t i = 0; i < d.scans.size(); ++i) events_.push_back({d.scans[i].t, 1, i});
  if (d.camera) {
    for (size_t i = 0; i < d.images.size(); ++i) events_.push_back({d.images[i].t, 2, i});
  }
  if (d.groundtruth) {
    for (size_t i = 0; i < d.groundtruth->size(); ++i) events_.push_back({(*d.groundtruth)[i].t, 3, i});
  }
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  if (events_.empty()) throw InputError({dataset_dir, 0, ""}, "the dataset holds no messages");
  if (events_.front().t < 0.0)
    throw InputError({dataset_dir, 0, "t"}, "times before 0 cannot be ROS time stamps");
  start_s_ = events_.front().t;
  end_s_ = events_.back().t;
  scan_time_ = MedianScanPeriod(d.scans);
}

int DatasetMessages::TopicIndex(const std::string& name) const {
  for (size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void DatasetMessages::ForEach(const std::function<void(const OutEvent&)>& on_message) const {
  TFMessage mounts;
  mounts.transforms.push_back(ToTransform(d_.info.laser.base_from_laser.ToIsometry3(d_.info.laser.height_m),
                                          kBaseFrame, kLaserFrame, start_s_));
  if (d_.info.camera) {
    mounts.transforms.push_back(
        ToTransform(d_.info.camera->base_from_camera, kBaseFrame, kCameraFrame, start_s_));
  }
  on_message({0, start_s_, std::move(mounts)});
  const int odom = TopicIndex("/odom"), tf = TopicIndex("/tf"), scan = TopicIndex("/scan");
  const int image = TopicIndex(compressed_images_ ? "/camera/image_raw/compressed" : "/camera/image_raw");
  const int info = TopicIndex("/camera/camera_info"), truth = TopicIndex("/ground_truth");
  for (const Event& e : events_) {
    if (e.stream == 0) {
      const Eigen::Isometry3d odom_from_base = d_.odometry[e.index].odom_from_base.ToIsometry3();
      Odometry message = ToOdometry(odom_from_base, kOdomFrame, e.t);
      SetTwist(d_.odometry, e.index, &message);
      on_message({odom, e.t, std::move(message)});
      TFMessage transforms;
      transforms.transforms.push_back(ToTransform(odom_from_base, kOdomFrame, kBaseFrame, e.t));
      on_message({tf, e.t, std::move(transforms)});
    } else if (e.stream == 1) {
      on_message({scan, e.t, ToLaserScan(d_.scans[e.index], d_.info.laser, scan_time_)});
    } else if (e.stream == 2) {
      const ImageRecord& record = d_.images[e.index];
      const std::string path = d_.PathOf(record.file);
      if (compressed_images_) {
        CompressedImage message;
        message.header = MakeHeader(record.t, kCameraFrame);
        message.data = ReadBytes(path);
        const CompressedFormat format = DetectCompressedFormat(message.data);
        if (format == CompressedFormat::kUnknown) throw InputError({path, 0, ""}, "not a PNG or JPEG file");
        message.format = CompressedFormatString(format, ChannelsOf(message.data, format));
        on_message({image, record.t, std::move(message)});
      } else {
        cv::Mat pixels = cv::imread(path, cv::IMREAD_UNCHANGED);
        if (pixels.empty()) throw InputError({path, 0, ""}, "cannot read the image");
        if (pixels.channels() == 4) cv::cvtColor(pixels, pixels, cv::COLOR_BGRA2BGR);
        if (pixels.depth() != CV_8U && pixels.type() != CV_16UC1) {
          throw InputError({path, 0, ""}, "only 8-bit gray/colour and 16-bit gray images can be exported");
        }
        Image message;
        ImageToMessage(pixels, &message);
        message.header = MakeHeader(record.t, kCameraFrame);
        on_message({image, record.t, std::move(message)});
      }
      CameraInfo camera;
      CameraToInfo(*d_.camera, &camera);
      camera.header = MakeHeader(record.t, kCameraFrame);
      on_message({info, record.t, std::move(camera)});
    } else {
      on_message({truth, e.t, ToOdometry((*d_.groundtruth)[e.index].pose, kMapFrame, e.t)});
    }
  }
}

}  // namespace twintag::rosbag_io
