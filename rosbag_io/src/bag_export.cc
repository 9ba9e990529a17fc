#include "twintag/rosbag_io/bag_export.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/ros_msgs/camera_info_conversion.h"
#include "twintag/ros_msgs/image_conversion.h"

namespace twintag::rosbag_io {

namespace fs = std::filesystem;
using namespace twintag::ros_msgs;  // NOLINT: the message conversions, one owner.

namespace {

constexpr const char* kOdomFrame = "odom";
constexpr const char* kBaseFrame = "base_link";
constexpr const char* kLaserFrame = "laser";
constexpr const char* kCameraFrame = "camera";
constexpr const char* kMapFrame = "map";

ros::Time Stamp(double t) { return ros::Time(t); }
// rosbag refuses a record time of 0; a header stamp of 0 is kept as is.
ros::Time RecordTime(double t) { return std::max(ros::Time(t), ros::TIME_MIN); }

geometry_msgs::Quaternion ToQuaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion out;
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
  return out;
}

geometry_msgs::TransformStamped ToTransform(const Eigen::Isometry3d& parent_from_child,
                                            const std::string& parent, const std::string& child, double t) {
  geometry_msgs::TransformStamped out;
  out.header.stamp = Stamp(t);
  out.header.frame_id = parent;
  out.child_frame_id = child;
  out.transform.translation.x = parent_from_child.translation().x();
  out.transform.translation.y = parent_from_child.translation().y();
  out.transform.translation.z = parent_from_child.translation().z();
  out.transform.rotation = ToQuaternion(Eigen::Quaterniond(parent_from_child.linear()));
  return out;
}

nav_msgs::Odometry ToOdometry(const Eigen::Isometry3d& frame_from_base, const std::string& frame, double t) {
  nav_msgs::Odometry out;
  out.header.stamp = Stamp(t);
  out.header.frame_id = frame;
  out.child_frame_id = kBaseFrame;
  out.pose.pose.position.x = frame_from_base.translation().x();
  out.pose.pose.position.y = frame_from_base.translation().y();
  out.pose.pose.position.z = frame_from_base.translation().z();
  out.pose.pose.orientation = ToQuaternion(Eigen::Quaterniond(frame_from_base.linear()));
  return out;
}

// Velocities in the base frame from neighbouring samples (nav_msgs/Odometry's
// twist is in child_frame_id).
void SetTwist(const std::vector<OdomSample>& odometry, size_t i, nav_msgs::Odometry* message) {
  if (odometry.size() < 2) return;
  const size_t a = i == 0 ? 0 : i - 1, b = i == 0 ? 1 : i;
  const double dt = odometry[b].t - odometry[a].t;
  if (!(dt > 0.0)) return;
  const Pose2 delta = odometry[a].odom_from_base.inverse() * odometry[b].odom_from_base;
  message->twist.twist.linear.x = delta.x / dt;
  message->twist.twist.linear.y = delta.y / dt;
  message->twist.twist.angular.z = delta.yaw / dt;
}

sensor_msgs::LaserScan ToLaserScan(const Scan& scan, const LaserSpec& laser, float scan_time) {
  sensor_msgs::LaserScan out;
  out.header.stamp = Stamp(scan.t);
  out.header.frame_id = kLaserFrame;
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

// One message to write: the streams are merged by time.
struct Event {
  double t = 0.0;
  int stream = 0;  // 0 odometry, 1 scan, 2 image, 3 ground truth.
  size_t index = 0;
};

class BagWriter {
 public:
  BagWriter(const std::string& path, BagCompression compression) {
    bag_.open(path, rosbag::bagmode::Write);
    if (compression == BagCompression::kLz4) bag_.setCompression(rosbag::compression::LZ4);
    if (compression == BagCompression::kBz2) bag_.setCompression(rosbag::compression::BZ2);
  }
  template <typename M>
  void Write(const std::string& topic, double t, const M& message, bool latched = false) {
    if (latched) {
      auto header = boost::make_shared<ros::M_string>();
      // A given connection header is stored as is: it must carry the type too.
      (*header)["callerid"] = "/twintag_export";
      (*header)["latching"] = "1";
      (*header)["topic"] = topic;
      (*header)["type"] = ros::message_traits::DataType<M>::value();
      (*header)["md5sum"] = ros::message_traits::MD5Sum<M>::value();
      (*header)["message_definition"] = ros::message_traits::Definition<M>::value();
      bag_.write(topic, RecordTime(t), message, header);
    } else {
      bag_.write(topic, RecordTime(t), message);
    }
    Count(topic, ros::message_traits::DataType<M>::value());
  }
  void Close() { bag_.close(); }
  const std::vector<RosbagExportSummary::Topic>& topics() const { return topics_; }

 private:
  void Count(const std::string& topic, const std::string& type) {
    for (auto& t : topics_) {
      if (t.topic == topic) {
        ++t.messages;
        return;
      }
    }
    topics_.push_back({topic, type, 1});
  }
  rosbag::Bag bag_;
  std::vector<RosbagExportSummary::Topic> topics_;
};

void WriteStatic(const Dataset& d, double t0, BagWriter* bag) {
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(ToTransform(d.info.laser.base_from_laser.ToIsometry3(d.info.laser.height_m),
                                      kBaseFrame, kLaserFrame, t0));
  if (d.info.camera) {
    tf.transforms.push_back(ToTransform(d.info.camera->base_from_camera, kBaseFrame, kCameraFrame, t0));
  }
  bag->Write("/tf_static", t0, tf, /*latched=*/true);
}

void WriteImage(const Dataset& d, size_t i, bool compressed, BagWriter* bag) {
  const ImageRecord& record = d.images[i];
  const std::string path = d.PathOf(record.file);
  if (compressed) {
    sensor_msgs::CompressedImage message;
    message.header.stamp = Stamp(record.t);
    message.header.frame_id = kCameraFrame;
    message.data = ReadBytes(path);
    const CompressedFormat format = DetectCompressedFormat(message.data);
    if (format == CompressedFormat::kUnknown) throw InputError({path, 0, ""}, "not a PNG or JPEG file");
    message.format = CompressedFormatString(format, ChannelsOf(message.data, format));
    bag->Write("/camera/image_raw/compressed", record.t, message);
  } else {
    cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw InputError({path, 0, ""}, "cannot read the image");
    if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    if (image.depth() != CV_8U && image.type() != CV_16UC1) {
      throw InputError({path, 0, ""}, "only 8-bit gray/colour and 16-bit gray images can be exported");
    }
    sensor_msgs::Image message;
    ImageToMessage(image, &message);
    message.header.stamp = Stamp(record.t);
    message.header.frame_id = kCameraFrame;
    bag->Write("/camera/image_raw", record.t, message);
  }
  sensor_msgs::CameraInfo info;
  CameraToInfo(*d.camera, &info);
  info.header.stamp = Stamp(record.t);
  info.header.frame_id = kCameraFrame;
  bag->Write("/camera/camera_info", record.t, info);
}

std::vector<Event> MergeByTime(const Dataset& d) {
  std::vector<Event> events;
  for (size_t i = 0; i < d.odometry.size(); ++i) events.push_back({d.odometry[i].t, 0, i});
  for (size_t i = 0; i < d.scans.size(); ++i) events.push_back({d.scans[i].t, 1, i});
  for (size_t i = 0; i < d.images.size(); ++i) events.push_back({d.images[i].t, 2, i});
  if (d.groundtruth) {
    for (size_t i = 0; i < d.groundtruth->size(); ++i) events.push_back({(*d.groundtruth)[i].t, 3, i});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  return events;
}

float MedianScanPeriod(const std::vector<Scan>& scans) {
  std::vector<double> periods;
  for (size_t i = 1; i < scans.size(); ++i) periods.push_back(scans[i].t - scans[i - 1].t);
  if (periods.empty()) return 0.0f;
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  return static_cast<float>(periods[periods.size() / 2]);
}

// Deletes the partial bag unless the export completed.
struct PartialFile {
  std::string path;
  bool keep = false;
  ~PartialFile() {
    if (!keep) {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  }
};

}  // namespace

RosbagExportSummary ExportRosbag(const std::string& dataset_dir, const std::string& bag_path,
                                 const RosbagExportOptions& options) {
  const Dataset d = Dataset::Load(dataset_dir);
  if (fs::exists(bag_path) && !options.overwrite) {
    throw InputError({bag_path, 0, ""}, "already exists (use --overwrite to replace it)");
  }
  const std::vector<Event> events = MergeByTime(d);
  if (events.empty()) throw InputError({dataset_dir, 0, ""}, "the dataset holds no messages");
  if (events.front().t < 0.0) {
    throw InputError({dataset_dir, 0, "t"}, "times before 0 cannot be ROS time stamps");
  }
  PartialFile partial{bag_path + ".partial"};
  RosbagExportSummary summary;
  try {
    BagWriter bag(partial.path, options.compression);
    const double t0 = events.front().t;
    WriteStatic(d, t0, &bag);
    const float scan_time = MedianScanPeriod(d.scans);
    Progress progress("export", static_cast<long>(events.size()), options.progress);
    long done = 0;
    for (const Event& e : events) {
      if (e.stream == 0) {
        const Eigen::Isometry3d odom_from_base = d.odometry[e.index].odom_from_base.ToIsometry3();
        nav_msgs::Odometry odom = ToOdometry(odom_from_base, kOdomFrame, e.t);
        SetTwist(d.odometry, e.index, &odom);
        bag.Write("/odom", e.t, odom);
        tf2_msgs::TFMessage tf;
        tf.transforms.push_back(ToTransform(odom_from_base, kOdomFrame, kBaseFrame, e.t));
        bag.Write("/tf", e.t, tf);
      } else if (e.stream == 1) {
        bag.Write("/scan", e.t, ToLaserScan(d.scans[e.index], d.info.laser, scan_time));
      } else if (e.stream == 2) {
        WriteImage(d, e.index, options.compressed_images, &bag);
      } else {
        bag.Write("/ground_truth", e.t, ToOdometry((*d.groundtruth)[e.index].pose, kMapFrame, e.t));
      }
      progress.Update(++done);
    }
    progress.Finish();
    bag.Close();
    summary.topics = bag.topics();
    summary.start_s = t0;
    summary.end_s = events.back().t;
  } catch (const rosbag::BagException& e) {
    throw JobError("cannot write " + bag_path + ": " + e.what());
  }
  std::error_code error;
  fs::rename(partial.path, bag_path, error);
  if (error) throw JobError("cannot move the bag into place at " + bag_path + ": " + error.message());
  partial.keep = true;
  summary.bytes = static_cast<long>(fs::file_size(bag_path));
  return summary;
}

}  // namespace twintag::rosbag_io
