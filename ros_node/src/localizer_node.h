#pragma once
// twintag_localizer: amcl's interface over the live localizer. Message
// conversion and plumbing only; every decision is in twintag::live. Scans,
// commands and services run on the node's main callback queue (one thread);
// images on a queue of their own, handed to the detection thread, so no
// scan waits for an image. Private.

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <image_transport/image_transport.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/SetMap.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "node_params.h"
#include "twintag/common/camera_model.h"
#include "twintag/live/live_localizer.h"
#include "twintag/live/tag_worker.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::ros_node {

class LocalizerNode {
 public:
  // Throws std::runtime_error / InputError naming the file or parameter.
  LocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~LocalizerNode();
  // Spins until shutdown: the main queue here, images on their own thread.
  void Spin();

 private:
  struct MapState {
    mapping::OccupancyGrid grid;
    std::unique_ptr<localization::DistanceField> field;
  };

  void InstallMap(mapping::OccupancyGrid grid, const std::optional<Pose2>& initial_pose);
  void PublishMap();

  void OnScan(const sensor_msgs::LaserScanConstPtr& message);
  void OnInitialPose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& message);
  void OnMap(const nav_msgs::OccupancyGridConstPtr& message);
  void OnImage(const sensor_msgs::ImageConstPtr& message);
  void OnCompressedImage(const sensor_msgs::CompressedImageConstPtr& message);
  void OnCameraInfo(const sensor_msgs::CameraInfoConstPtr& message);
  void SubmitImage(const std_msgs::Header& header, const cv::Mat& image);
  double YawRateBefore(const ros::Time& stamp) const;
  bool OnGlobalLocalization(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool OnNoMotionUpdate(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool OnSetMap(nav_msgs::SetMap::Request& request, nav_msgs::SetMap::Response& response);
  bool OnStaticMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response);

  void TakeTagBatches();
  void PublishPose(const ros::Time& stamp, const localization::LocalizerOutput& output);
  void PublishTransform(const ros::Time& stamp);
  void PublishState(const live::LiveStatus& status);
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, private_nh_;
  NodeConfig config_;
  std::optional<tagdb::TagDatabase> database_;
  double default_tag_size_m_ = 0.16;
  std::unique_ptr<MapState> map_;
  std::unique_ptr<live::LiveLocalizer> live_;
  std::unique_ptr<live::TagWorker> worker_;
  std::vector<live::TagBatch> later_batches_;  // Detected images newer than the last scan.
  std::string last_state_;                     // As last published on localization_state.

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  message_filters::Subscriber<sensor_msgs::LaserScan> scan_subscriber_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;
  ros::Subscriber initial_pose_subscriber_, map_subscriber_, camera_info_subscriber_, compressed_subscriber_;
  image_transport::Subscriber image_subscriber_;
  ros::Publisher pose_publisher_, cloud_publisher_, tag_pose_publisher_, state_publisher_, score_publisher_;
  ros::Publisher map_publisher_, map_metadata_publisher_;
  ros::ServiceServer global_service_, nomotion_service_, set_map_service_, static_map_service_;
  diagnostic_updater::Updater diagnostics_;

  // The image queue and its spinner.
  ros::NodeHandle image_nh_;
  ros::CallbackQueue image_queue_;
  std::mutex camera_mutex_;
  std::optional<CameraModel> camera_;  // From camera_info.
  std::string camera_info_problem_;

  // Last published correction (kept while lost, as amcl does).
  std::optional<Pose2> map_from_odom_;
  ros::Time last_scan_stamp_;
  std::string last_scan_problem_;
  long scans_filtered_out_ = 0;  // Dropped by the tf message filter.
  long scans_unusable_ = 0;      // Conversion failed or no transform.
  long invalid_readings_ = 0;
  std::atomic<long> images_without_camera_info_{0};
  std::atomic<long> images_unusable_{0};
  std::atomic<long> images_without_transform_{0};
  long tag_fixes_published_ = 0;
  double last_scan_ms_ = 0.0;
  // Scan arrival (the callback, after the tf filter) to map -> odom sent, the
  // last kLatencyWindow scans: the diagnostics' median and max.
  static constexpr size_t kLatencyWindow = 1000;
  struct LatencyWindow {
    std::vector<double> ms;
    size_t next = 0;
    void Add(double value);
    bool empty() const { return ms.empty(); }
  };
  LatencyWindow scan_latency_, update_latency_;  // All scans; scans that ran a filter update.
  double map_load_s_ = 0.0, field_build_s_ = 0.0, startup_s_ = 0.0;
  bool map_received_ = false;
};

}  // namespace twintag::ros_node
