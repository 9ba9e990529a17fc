#include "localizer_node.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PoseArray.h>
#include <ros/names.h>
#include <std_msgs/Float32.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "conversions.h"
#include "twintag/mapping/map_io.h"
#include "twintag/ros_msgs/ros1_conversion.h"
#include "twintag/rosmsg/camera_info_conversion.h"

namespace twintag::ros_node {

namespace {

constexpr int kScanQueue = 100;  // Scans held while their odometry arrives.
constexpr double kDiagnosticsPeriodS = 1.0;

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

}  // namespace

LocalizerNode::LocalizerNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), config_(ReadNodeConfig(private_nh)), tf_listener_(tf_buffer_) {
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& key : config_.ignored)
    ROS_WARN("~%s is an amcl parameter twintag does not use", key.c_str());
  if (!config_.tag_db.empty()) {
    database_ = tagdb::ReadTagDatabase(config_.tag_db);
    if (!database_->tags.empty()) default_tag_size_m_ = database_->tags.front().size_m;
    config_.detector.family = database_->family;
    worker_ = std::make_unique<live::TagWorker>(config_.detector, &*database_, default_tag_size_m_,
                                                config_.measurement);
  }
  if (!config_.use_map_topic) {
    map_publisher_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, /*latch=*/true);
    map_metadata_publisher_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, /*latch=*/true);
    const auto load_start = std::chrono::steady_clock::now();
    mapping::OccupancyGrid grid = mapping::ReadMap(config_.map_yaml);
    if (const std::string used = localization::ApplyMapOdometryCalibration(config_.map_yaml, &config_.amcl);
        !used.empty())
      ROS_INFO("%s", used.c_str());
    map_load_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    InstallMap(std::move(grid), config_.initial_pose);
    static_map_service_ = nh_.advertiseService("static_map", &LocalizerNode::OnStaticMap, this);
  } else {
    map_subscriber_ = nh_.subscribe("map", 1, &LocalizerNode::OnMap, this);
  }

  pose_publisher_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 20, /*latch=*/true);
  cloud_publisher_ = nh_.advertise<geometry_msgs::PoseArray>("particlecloud", 2, /*latch=*/true);
  tag_pose_publisher_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("tag_pose", 2);
  state_publisher_ = nh_.advertise<std_msgs::String>("localization_state", 2, /*latch=*/true);
  score_publisher_ = nh_.advertise<std_msgs::Float32>("localization_score", 2);

  scan_subscriber_.subscribe(nh_, "scan", kScanQueue);
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(
      scan_subscriber_, tf_buffer_, config_.odom_frame_id, kScanQueue, nh_);
  scan_filter_->registerCallback(boost::bind(&LocalizerNode::OnScan, this, boost::placeholders::_1));
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScanConstPtr&, tf2_ros::filter_failure_reasons::FilterFailureReason) {
        ++scans_filtered_out_;
      });
  initial_pose_subscriber_ = nh_.subscribe("initialpose", 2, &LocalizerNode::OnInitialPose, this);
  global_service_ = nh_.advertiseService("global_localization", &LocalizerNode::OnGlobalLocalization, this);
  nomotion_service_ = nh_.advertiseService("request_nomotion_update", &LocalizerNode::OnNoMotionUpdate, this);
  set_map_service_ = nh_.advertiseService("set_map", &LocalizerNode::OnSetMap, this);

  if (worker_) {
    image_nh_ = nh_;
    image_nh_.setCallbackQueue(&image_queue_);
    const std::string image_topic = nh_.resolveName("image");
    if (config_.image_transport == "compressed") {
      // Debian ships no image_transport plugins: the compressed topic is
      // read directly and decoded with OpenCV.
      compressed_subscriber_ =
          image_nh_.subscribe(image_topic + "/compressed", 2, &LocalizerNode::OnCompressedImage, this);
    } else {
      image_transport::ImageTransport transport(image_nh_);
      image_subscriber_ = transport.subscribe(image_topic, 2, &LocalizerNode::OnImage, this,
                                              image_transport::TransportHints("raw"));
    }
    const std::string info_topic = ros::names::parentNamespace(image_topic) + "/camera_info";
    camera_info_subscriber_ = image_nh_.subscribe(info_topic, 2, &LocalizerNode::OnCameraInfo, this);
    ROS_INFO("twintag_localizer: tags from %s (%s) and %s", image_topic.c_str(),
             config_.image_transport.c_str(), info_topic.c_str());
  }
  diagnostics_.setHardwareID("twintag_localizer");
  diagnostics_.add("localization", this, &LocalizerNode::Diagnose);
  PublishState(live_ ? live_->status() : live::LiveStatus());
  startup_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ROS_INFO("twintag_localizer: up in %.3f s (map %.3f s, likelihood field %.3f s)", startup_s_, map_load_s_,
           field_build_s_);
}

LocalizerNode::~LocalizerNode() = default;

void LocalizerNode::Spin() {
  ros::AsyncSpinner image_spinner(1, &image_queue_);
  image_spinner.start();
  const ros::WallTimer diagnostics_timer =
      nh_.createWallTimer(ros::WallDuration(kDiagnosticsPeriodS), [this](const ros::WallTimerEvent&) {
        diagnostics_.force_update();
      });  // Wall time: also when a bag's clock stops.
  ros::spin();
  image_spinner.stop();
  if (live_ && live_->SavePose())
    ROS_INFO("twintag_localizer: pose saved to %s", config_.live.pose_file.c_str());
}

void LocalizerNode::InstallMap(mapping::OccupancyGrid grid, const std::optional<Pose2>& initial_pose) {
  auto state = std::make_unique<MapState>();
  state->grid = std::move(grid);
  const auto field_start = std::chrono::steady_clock::now();
  state->field = std::make_unique<localization::DistanceField>(
      localization::DistanceField::Build(state->grid, config_.amcl.sensor.laser_likelihood_max_dist));
  field_build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - field_start).count();
  localization::LocalizerSetup setup;
  setup.grid = &state->grid;
  setup.field = state->field.get();
  setup.database = database_ ? &*database_ : nullptr;
  setup.params = config_.amcl;
  setup.fix = config_.fix;
  setup.seed = config_.seed;
  auto live = std::make_unique<live::LiveLocalizer>(setup, config_.live);
  live_ = std::move(live);  // Before the old map goes: the old localizer points into it.
  map_ = std::move(state);
  map_from_odom_.reset();
  if (initial_pose) {
    const Eigen::Matrix3d covariance =
        Eigen::Vector3d(config_.amcl.filter.initial_cov_xx, config_.amcl.filter.initial_cov_yy,
                        config_.amcl.filter.initial_cov_aa)
            .asDiagonal();
    live_->SetInitialPose(last_scan_stamp_.toSec(), *initial_pose, covariance);
  }
  if (!config_.use_map_topic) PublishMap();
}

void LocalizerNode::PublishMap() {
  nav_msgs::OccupancyGrid message;
  GridToMsg(map_->grid, &message);
  message.header.frame_id = config_.global_frame_id;
  message.header.stamp = ros::Time::now();
  message.info.map_load_time = message.header.stamp;
  map_publisher_.publish(message);
  map_metadata_publisher_.publish(message.info);
}

void LocalizerNode::OnMap(const nav_msgs::OccupancyGridConstPtr& message) {
  if (config_.first_map_only && map_received_) return;
  try {
    std::optional<Pose2> keep;
    if (live_ && live_->stream() && live_->stream()->localizer().following() && map_from_odom_) {
      keep = live_->stream()->localizer().estimate();
    } else {
      keep = config_.initial_pose;
    }
    InstallMap(GridFromMsg(*message), keep);
    map_received_ = true;
  } catch (const std::exception& e) {
    ROS_ERROR("twintag_localizer: map on %s refused: %s", map_subscriber_.getTopic().c_str(), e.what());
  }
}

void LocalizerNode::OnScan(const sensor_msgs::LaserScanConstPtr& message) {
  if (!live_) return;  // use_map_topic and no map yet.
  const auto start = std::chrono::steady_clock::now();
  const ros::Time stamp = message->header.stamp;
  const double t = stamp.toSec();
  Eigen::Isometry3d odom_from_base, base_from_laser;
  try {
    odom_from_base = IsometryFromMsg(
        tf_buffer_.lookupTransform(config_.odom_frame_id, config_.base_frame_id, stamp).transform);
    base_from_laser = IsometryFromMsg(
        tf_buffer_.lookupTransform(config_.base_frame_id, message->header.frame_id, stamp).transform);
  } catch (const tf2::TransformException& e) {
    ++scans_unusable_;
    last_scan_problem_ = std::string("transform: ") + e.what();
    return;
  }
  LaserSpec laser;
  Scan scan;
  if (const std::string why = ScanFromMsg(*message, base_from_laser, &laser, &scan, &invalid_readings_);
      !why.empty()) {
    ++scans_unusable_;
    last_scan_problem_ = "scan on " + scan_subscriber_.getTopic() + ": " + why;
    return;
  }
  scan.t = t;
  try {
    live_->AddOdometry(t, Pose2::FromIsometry3(odom_from_base));
  } catch (const InputError& e) {
    ++scans_unusable_;
    last_scan_problem_ =
        std::string("older than the last scan (out of order, or a restarted clock): ") + e.what();
    return;
  }
  last_scan_stamp_ = stamp;
  TakeTagBatches();
  const live::LiveScanOutput out = live_->AddScan(t, laser, scan);
  if (!out.accepted) {
    last_scan_problem_ = "scan on " + scan_subscriber_.getTopic() + ": " + out.refusal;
  }
  if (out.has_pose) map_from_odom_ = out.map_from_odom;
  if (map_from_odom_ && config_.tf_broadcast) PublishTransform(stamp);
  last_scan_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (map_from_odom_) {
    scan_latency_.Add(last_scan_ms_);
    if (out.output.scan.updated) update_latency_.Add(last_scan_ms_);
  }
  if (out.has_pose) {
    PublishPose(stamp, out.output);
    if (out.output.scan.updated && cloud_publisher_.getNumSubscribers() > 0) {
      geometry_msgs::PoseArray cloud;
      cloud.header.frame_id = config_.global_frame_id;
      cloud.header.stamp = stamp;
      for (const localization::Particle& p : live_->stream()->localizer().filter().particles())
        cloud.poses.push_back(PoseToMsg(p.map_from_base));
      cloud_publisher_.publish(cloud);
    }
  }
  PublishState(out.status);
}

void LocalizerNode::LatencyWindow::Add(double value) {
  if (ms.size() < kLatencyWindow) {
    ms.push_back(value);
  } else {
    ms[next] = value;
    next = (next + 1) % kLatencyWindow;
  }
}

void LocalizerNode::TakeTagBatches() {
  if (!worker_) return;
  std::vector<live::TagBatch> batches = worker_->Take();
  batches.insert(batches.begin(), std::make_move_iterator(later_batches_.begin()),
                 std::make_move_iterator(later_batches_.end()));
  later_batches_.clear();
  const double now = last_scan_stamp_.toSec();
  for (live::TagBatch& batch : batches) {
    if (batch.t > now) {
      later_batches_.push_back(std::move(batch));
      continue;
    }
    const live::LiveTagOutput out = live_->AddTags(batch.t, batch.observations);
    if (!out.accepted) continue;
    geometry_msgs::PoseWithCovarianceStamped fix;
    fix.header.frame_id = config_.global_frame_id;
    fix.header.stamp = ros::Time(batch.t);
    fix.pose.pose = PoseToMsg(out.output.sighting.fix.map_from_base);
    fix.pose.covariance = CovarianceToMsg(out.output.sighting.fix.covariance);
    tag_pose_publisher_.publish(fix);
    ++tag_fixes_published_;
  }
}

void LocalizerNode::PublishPose(const ros::Time& stamp, const localization::LocalizerOutput& output) {
  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header.frame_id = config_.global_frame_id;
  pose.header.stamp = stamp;
  pose.pose.pose = PoseToMsg(output.map_from_base);
  pose.pose.covariance = CovarianceToMsg(output.covariance);
  pose_publisher_.publish(pose);
}

void LocalizerNode::PublishTransform(const ros::Time& stamp) {
  geometry_msgs::TransformStamped transform;
  transform.header.frame_id = config_.global_frame_id;
  transform.child_frame_id = config_.odom_frame_id;
  // Ahead by the tolerance, as amcl: valid until the next scan arrives.
  transform.header.stamp = stamp + ros::Duration(config_.transform_tolerance);
  transform.transform = TransformToMsg(*map_from_odom_);
  tf_broadcaster_.sendTransform(transform);
}

void LocalizerNode::PublishState(const live::LiveStatus& status) {
  std_msgs::String state;
  state.data = std::string(localization::LocalizerStateName(status.state)) + " " +
               live::StateReasonName(status.reason) + (status.degraded ? " degraded" : "");
  if (state.data != last_state_) {
    state_publisher_.publish(state);
    last_state_ = state.data;
    ROS_INFO("twintag_localizer: %s", state.data.c_str());
  }
  std_msgs::Float32 score;
  score.data = static_cast<float>(status.score);
  score_publisher_.publish(score);
}

void LocalizerNode::OnInitialPose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& message) {
  if (!live_) return;
  const std::string frame = message->header.frame_id;
  if (!frame.empty() && frame != config_.global_frame_id && frame != "/" + config_.global_frame_id) {
    ROS_WARN("twintag_localizer: initialpose in frame '%s' ignored (expected %s)", frame.c_str(),
             config_.global_frame_id.c_str());
    return;
  }
  const double t = message->header.stamp.isZero() ? last_scan_stamp_.toSec() : message->header.stamp.toSec();
  Pose2 pose;
  try {
    pose = PoseFromMsg(message->pose.pose);
  } catch (const std::invalid_argument& e) {
    ROS_WARN("twintag_localizer: initialpose ignored: %s", e.what());
    return;
  }
  if (const std::string note = live_->SetInitialPose(t, pose, CovarianceFromMsg(message->pose.covariance));
      !note.empty()) {
    ROS_WARN("twintag_localizer: initialpose: %s", note.c_str());
  } else {
    ROS_INFO("twintag_localizer: initial pose received");
  }
}

bool LocalizerNode::OnGlobalLocalization(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  if (live_) live_->GlobalLocalization();
  if (live_) PublishState(live_->status());
  return true;
}

bool LocalizerNode::OnNoMotionUpdate(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  if (live_) live_->RequestNoMotionUpdate();
  return true;
}

bool LocalizerNode::OnSetMap(nav_msgs::SetMap::Request& request, nav_msgs::SetMap::Response& response) {
  try {
    mapping::OccupancyGrid grid = GridFromMsg(request.map);
    InstallMap(std::move(grid), std::nullopt);
    live_->SetInitialPose(
        request.initial_pose.header.stamp.isZero() ? last_scan_stamp_.toSec()
                                                   : request.initial_pose.header.stamp.toSec(),
        PoseFromMsg(request.initial_pose.pose.pose), CovarianceFromMsg(request.initial_pose.pose.covariance));
    response.success = true;
  } catch (const std::exception& e) {
    ROS_ERROR("twintag_localizer: set_map refused: %s", e.what());
    response.success = false;
  }
  return true;
}

bool LocalizerNode::OnStaticMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response) {
  GridToMsg(map_->grid, &response.map);
  response.map.header.frame_id = config_.global_frame_id;
  response.map.header.stamp = ros::Time::now();
  return true;
}

void LocalizerNode::OnCameraInfo(const sensor_msgs::CameraInfoConstPtr& message) {
  std::string why;
  const CameraModel camera = rosmsg::CameraFromInfo(ros_msgs::FromRos1(*message), &why);
  std::lock_guard<std::mutex> lock(camera_mutex_);
  if (!why.empty()) {
    camera_.reset();
    camera_info_problem_ = why;
    return;
  }
  camera_ = camera;
  camera_info_problem_.clear();
}

void LocalizerNode::OnImage(const sensor_msgs::ImageConstPtr& message) {
  cv_bridge::CvImageConstPtr gray;
  try {
    gray = cv_bridge::toCvShare(message, "mono8");
  } catch (const std::exception&) {  // cv_bridge::Exception, or OpenCV's on a malformed message.
    ++images_unusable_;
    return;
  }
  SubmitImage(message->header, gray->image);
}

void LocalizerNode::OnCompressedImage(const sensor_msgs::CompressedImageConstPtr& message) {
  cv::Mat gray;
  try {
    gray = cv::imdecode(message->data, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
  }
  if (gray.empty()) {
    ++images_unusable_;
    return;
  }
  SubmitImage(message->header, gray);
}

// The base's turn rate over the 0.1 s before an image (its motion blur
// widens the tag model's errors); 0 when tf cannot say yet.
double LocalizerNode::YawRateBefore(const ros::Time& stamp) const {
  const ros::Duration window(0.1);
  if (stamp.toSec() <= window.toSec()) return 0.0;
  try {
    const Pose2 at = Pose2::FromIsometry3(IsometryFromMsg(
        tf_buffer_.lookupTransform(config_.odom_frame_id, config_.base_frame_id, stamp).transform));
    const Pose2 before = Pose2::FromIsometry3(IsometryFromMsg(
        tf_buffer_.lookupTransform(config_.odom_frame_id, config_.base_frame_id, stamp - window).transform));
    return NormalizeAngle(at.yaw - before.yaw) / window.toSec();
  } catch (const tf2::TransformException&) {
    return 0.0;
  }
}

void LocalizerNode::SubmitImage(const std_msgs::Header& header, const cv::Mat& image) {
  live::CameraFrame frame;
  {
    std::lock_guard<std::mutex> lock(camera_mutex_);
    if (!camera_) {
      ++images_without_camera_info_;
      return;
    }
    frame.camera = *camera_;
  }
  try {
    // The mount is static: the latest transform.
    frame.base_from_camera = IsometryFromMsg(
        tf_buffer_.lookupTransform(config_.base_frame_id, header.frame_id, ros::Time(0)).transform);
  } catch (const tf2::TransformException&) {
    ++images_without_transform_;
    return;
  }
  frame.t = header.stamp.toSec();
  frame.yaw_rate_radps = YawRateBefore(header.stamp);
  frame.width = image.cols;
  frame.height = image.rows;
  frame.gray.resize(static_cast<size_t>(image.cols) * image.rows);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(&frame.gray[static_cast<size_t>(r) * image.cols], image.ptr(r), image.cols);
  worker_->Submit(std::move(frame));
}

void LocalizerNode::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const live::LiveStatus s = live_ ? live_->status() : live::LiveStatus();
  using diagnostic_msgs::DiagnosticStatus;
  const unsigned char level = s.state == localization::LocalizerState::kTracking && !s.degraded
                                  ? DiagnosticStatus::OK
                              : s.state != localization::LocalizerState::kLost ? DiagnosticStatus::WARN
                                                                               : DiagnosticStatus::ERROR;
  status.summary(level, std::string(localization::LocalizerStateName(s.state)) + ": " +
                            live::StateReasonName(s.reason) +
                            (s.degraded ? " (degraded: the scans leave a direction to the odometry)" : ""));
  status.add("score", Fixed(s.score, 3));
  status.add("degraded", s.degraded ? "true" : "false");
  status.add("position sigma m", Fixed(s.position_sigma_m, 3));
  status.add("particles", s.particles);
  status.add("last scan ms", Fixed(last_scan_ms_, 3));
  for (const auto& [name, window] : {std::pair<const char*, const LatencyWindow*>{"", &scan_latency_},
                                     {" (filter updates)", &update_latency_}}) {
    if (window->empty()) continue;
    std::vector<double> sorted = window->ms;
    std::sort(sorted.begin(), sorted.end());
    status.add(std::string("scan to map->odom median ms") + name, Fixed(sorted[sorted.size() / 2], 3));
    status.add(std::string("scan to map->odom max ms") + name, Fixed(sorted.back(), 3));
    status.add(std::string("scan latency samples") + name, static_cast<long>(sorted.size()));
  }
  status.add("start-up s", Fixed(startup_s_, 3));
  status.add("map load s", Fixed(map_load_s_, 3));
  status.add("likelihood field s", Fixed(field_build_s_, 3));
  if (live_) {
    const live::LiveCounters& c = live_->counters();
    status.add("scans", c.scans);
    status.add("scans refused (beam grid)", c.scans_refused);
    status.add("filter updates", c.filter_updates);
    status.add("tag batches", c.tag_batches);
    status.add("tag fixes accepted", c.fixes_accepted);
    status.add("tag fixes rejected", c.fixes_rejected);
    status.add("tag fixes not ok", c.fixes_not_ok);
    status.add("unknown tag sightings", c.unknown_tag_sightings);
    status.add("lost events", c.lost_events);
    status.add("pose file", live::PoseFileOutcomeName(live_->pose_file_outcome()));
    status.add("pose file writes", c.pose_file_writes);
    status.add("pose file write errors", c.pose_file_write_errors);
  }
  status.add("scans dropped by tf filter", scans_filtered_out_);
  status.add("scans unusable", scans_unusable_);
  status.add("invalid readings", invalid_readings_);
  status.add("last scan problem", last_scan_problem_);
  status.add("images without camera_info", images_without_camera_info_.load());
  status.add("images unusable", images_unusable_.load());
  status.add("images without camera transform", images_without_transform_.load());
  if (worker_) {
    const live::TagWorkerCounters w = worker_->counters();
    status.add("images detected", w.processed);
    status.add("images dropped (detector busy)", w.dropped);
    status.add("images refused (size vs camera_info)", w.refused);
  }
  {
    std::lock_guard<std::mutex> lock(camera_mutex_);
    status.add("camera_info problem", camera_info_problem_);
  }
}

}  // namespace twintag::ros_node
