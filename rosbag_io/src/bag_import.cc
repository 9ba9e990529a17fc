#include "twintag/rosbag_io/bag_import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "message_source.h"
#include "topic_selection.h"
#include "transform_tree.h"
#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/common/trajectory.h"
#include "twintag/rosmsg/camera_info_conversion.h"
#include "twintag/rosmsg/image_conversion.h"
#include "twintag/rosmsg/scan_grid.h"
#include "work_pool.h"

namespace twintag::rosbag_io {

namespace fs = std::filesystem;
using namespace twintag::rosmsg;  // NOLINT: the message conversions, one owner.

namespace {

// Beyond this the laser does not scan a horizontal plane.
constexpr double kMaxScanPlaneTiltRad = RadFromDeg(2.0);
constexpr int kPngCompression = 1;  // Lossless either way; level 1 is several times faster.

struct OdometryMessage {
  double t = 0.0;
  Eigen::Isometry3d odom_from_child;
  std::string frame, child;
};

struct ImageEntry {
  double t = 0.0;
  std::string file;
  std::string frame;
};

// Everything one pass over the bag collects.
struct BagContents {
  std::vector<RawLaserScan> scans;
  std::string laser_frame;
  std::vector<OdometryMessage> odometry;
  std::vector<TimedPose3> groundtruth;
  TransformTree tree;
  std::optional<CameraInfo> camera_info;
  int camera_info_changes = 0;
  std::vector<ImageEntry> images;
  std::string image_encoding;
  int zero_stamps = 0;
};

double StampOf(const Header& header, const SourceMessage& m, int* zero_stamps) {
  if (header.stamp.IsZero()) {  // Some drivers leave it unset: the recording time is all there is.
    ++*zero_stamps;
    return m.record_time.Seconds();
  }
  return header.stamp.Seconds();
}

std::string MessageWhere(const std::string& topic, long index, double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", t);
  return "topic " + topic + ", message " + std::to_string(index) + " (t=" + buffer + ")";
}

void ReadScan(const SourceMessage& m, BagContents* c) {
  const auto& scan = std::get<LaserScan>(m.message);
  RawLaserScan raw;
  raw.t = StampOf(scan.header, m, &c->zero_stamps);
  raw.angle_min = AngleFromFloat(scan.angle_min);
  raw.angle_max = AngleFromFloat(scan.angle_max);
  raw.angle_increment = AngleFromFloat(scan.angle_increment);
  raw.range_min = scan.range_min;
  raw.range_max = scan.range_max;
  raw.ranges = scan.ranges;
  raw.message_index = m.index;
  const std::string frame = StripSlash(scan.header.frame_id);
  if (c->scans.empty()) {
    c->laser_frame = frame;
  } else if (frame != c->laser_frame) {
    throw InputError({"", 0, "header.frame_id"}, MessageWhere(*m.topic, m.index, raw.t) + ": frame '" +
                                                     frame + "' differs from the first scan's '" +
                                                     c->laser_frame + "'");
  }
  c->scans.push_back(std::move(raw));
}

OdometryMessage ReadOdometry(const SourceMessage& m, int* zero_stamps) {
  const auto& odom = std::get<Odometry>(m.message);
  OdometryMessage o;
  o.t = StampOf(odom.header, m, zero_stamps);
  const auto& p = odom.pose.pose;
  o.odom_from_child.setIdentity();
  o.odom_from_child.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (!(q.norm() > 1e-6) || !o.odom_from_child.translation().allFinite()) {
    throw InputError({"", 0, "pose"}, MessageWhere(*m.topic, m.index, o.t) +
                                          ": the pose is not finite or has a zero quaternion");
  }
  o.odom_from_child.linear() = q.normalized().toRotationMatrix();
  o.frame = StripSlash(odom.header.frame_id);
  o.child = StripSlash(odom.child_frame_id);
  return o;
}

void ReadTf(const SourceMessage& m, BagContents* c) {
  const bool is_static = *m.topic == "/tf_static";
  for (const TransformStamped& t : std::get<TFMessage>(m.message).transforms) c->tree.Add(t, is_static);
}

void ReadCameraInfo(SourceMessage& m, BagContents* c) {
  auto& info = std::get<CameraInfo>(m.message);
  if (!c->camera_info) {
    c->camera_info = std::move(info);
  } else if (info.k != c->camera_info->k || info.d != c->camera_info->d) {
    ++c->camera_info_changes;
  }
}

// Raw images are encoded (PNG) by the pool; compressed ones are checked by
// decoding and written as recorded, byte for byte.
void ReadImage(SourceMessage& m, const std::string& staging, WorkPool* pool, BagContents* c) {
  const long index = static_cast<long>(c->images.size());
  char name[32];
  ImageEntry entry;
  if (auto* image = std::get_if<Image>(&m.message)) {
    entry.t = StampOf(image->header, m, &c->zero_stamps);
    entry.frame = StripSlash(image->header.frame_id);
    std::string why;
    cv::Mat pixels = ImageFromMessage(*image, &why);
    if (pixels.empty())
      throw InputError({"", 0, "encoding"}, MessageWhere(*m.topic, index, entry.t) + ": " + why);
    if (c->image_encoding.empty()) c->image_encoding = image->encoding;
    std::snprintf(name, sizeof(name), "images/%06ld.png", index);
    entry.file = name;
    const std::string path = staging + "/" + entry.file;
    pool->Submit([pixels, path]() -> WorkPool::Failure {
      if (!cv::imwrite(path, pixels, {cv::IMWRITE_PNG_COMPRESSION, kPngCompression})) {
        return {false, "cannot write " + path};
      }
      return {};
    });
  } else {
    auto& compressed = std::get<CompressedImage>(m.message);
    entry.t = StampOf(compressed.header, m, &c->zero_stamps);
    entry.frame = StripSlash(compressed.header.frame_id);
    const CompressedFormat format = DetectCompressedFormat(compressed.data);
    if (format == CompressedFormat::kUnknown) {
      throw InputError({"", 0, "format"}, MessageWhere(*m.topic, index, entry.t) + ": format '" +
                                              compressed.format +
                                              "' is not JPEG or PNG data (supported: jpeg, png)");
    }
    if (c->image_encoding.empty()) c->image_encoding = format == CompressedFormat::kPng ? "png" : "jpeg";
    std::snprintf(name, sizeof(name), "images/%06ld.%s", index, FileExtension(format));
    entry.file = name;
    const std::string path = staging + "/" + entry.file;
    const std::string where = MessageWhere(*m.topic, index, entry.t);
    pool->Submit([data = std::move(compressed.data), path, where]() -> WorkPool::Failure {
      const cv::Mat decoded = cv::imdecode(data, cv::IMREAD_UNCHANGED);
      if (decoded.empty()) return {true, where + ": the compressed image does not decode"};
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
      if (!out) return {false, "cannot write " + path};
      return {};
    });
  }
  c->images.push_back(std::move(entry));
}

BagContents ReadBag(MessageSource& source, const std::string& bag_path, const TopicChoice& choice,
                    const std::string& staging, const RosbagImportOptions& options) {
  std::map<std::string, MessageKind> topics;
  for (const std::string& tf : choice.tf) topics[tf] = MessageKind::kTf;
  topics[choice.scan] = MessageKind::kLaserScan;
  if (!choice.odometry.empty()) topics[choice.odometry] = MessageKind::kOdometry;
  if (!choice.groundtruth.empty()) topics[choice.groundtruth] = MessageKind::kOdometry;
  if (!choice.image.empty()) {
    topics[choice.image] = choice.image_compressed ? MessageKind::kCompressedImage : MessageKind::kImage;
  }
  if (!choice.camera_info.empty()) topics[choice.camera_info] = MessageKind::kCameraInfo;
  BagContents c;
  if (!choice.image.empty()) fs::create_directories(fs::path(staging) / "images");
  WorkPool pool(options.threads);
  Progress progress("import", source.MessageCount(topics), options.progress);
  long done = 0;
  source.Read(topics, [&](SourceMessage& m) {
    if (pool.failed()) return;  // The pool's failure is reported below.
    const std::string& topic = *m.topic;
    if (topic == choice.scan) {
      ReadScan(m, &c);
    } else if (topic == choice.odometry) {
      c.odometry.push_back(ReadOdometry(m, &c.zero_stamps));
    } else if (topic == choice.groundtruth) {
      const OdometryMessage o = ReadOdometry(m, &c.zero_stamps);
      c.groundtruth.push_back({o.t, o.odom_from_child});
    } else if (topic == choice.image) {
      ReadImage(m, staging, &pool, &c);
    } else if (topic == choice.camera_info) {
      ReadCameraInfo(m, &c);
    } else {
      ReadTf(m, &c);
    }
    progress.Update(++done);
  });
  pool.Finish(bag_path);
  progress.Finish();
  return c;
}

struct LaserMount {
  Pose2 base_from_laser;
  double height_m = 0.3;  // Not in a 2D mount; a typical mounting.
  bool mirrored = false;  // Mounted upside down.
  std::string source;
};

LaserMount ResolveLaserMount(const BagContents& c, const std::string& base_frame,
                             const std::string& scan_topic, const RosbagImportOptions& options,
                             const std::string& bag) {
  LaserMount mount;
  if (options.base_from_laser) {
    mount.base_from_laser = *options.base_from_laser;
    mount.source = "flag";
  } else {
    std::string why;
    const auto base_from_laser = c.tree.Latest(base_frame, c.laser_frame, &why);
    if (!base_from_laser) {
      throw InputError({bag, 0, "--base-from-laser"},
                       "no transform " + base_frame + " -> " + c.laser_frame + " (the frame of " +
                           scan_topic + ") in /tf_static or /tf (frames: " + c.tree.FrameList() +
                           "): give it with --base-from-laser X,Y,YAW, or the base with --base-frame");
    }
    const double up = base_from_laser->linear().col(2).z();
    if (std::abs(up) < std::cos(kMaxScanPlaneTiltRad)) {
      throw InputError({bag, 0, "/tf_static"},
                       "the laser frame " + c.laser_frame + " is tilted by " +
                           std::to_string(DegFromRad(std::acos(std::min(1.0, std::abs(up))))) + " deg from " +
                           base_frame + "'s horizontal plane; a 2D dataset needs a level scan");
    }
    mount.mirrored = up < 0.0;
    mount.base_from_laser = Pose2::FromIsometry3(*base_from_laser);
    mount.height_m = base_from_laser->translation().z();
    mount.source = "tf";
  }
  if (options.laser_height_m) mount.height_m = *options.laser_height_m;
  return mount;
}

std::vector<OdomSample> OdometryFromTopic(const BagContents& c, const std::string& base_frame,
                                          const std::string& topic, const std::string& bag) {
  if (c.odometry.empty()) throw InputError({bag, 0, ""}, "topic " + topic + " has no messages");
  const OdometryMessage& first = c.odometry.front();
  Eigen::Isometry3d child_from_base = Eigen::Isometry3d::Identity();
  if (first.child != base_frame) {
    std::string why;
    const auto found = c.tree.Latest(first.child, base_frame, &why);
    if (!found) {
      throw InputError({bag, 0, "--base-frame"}, "topic " + topic + " moves '" + first.child +
                                                     "' and there is no transform to the base frame '" +
                                                     base_frame + "' (frames: " + c.tree.FrameList() + ")");
    }
    child_from_base = *found;
  }
  std::vector<OdomSample> out;
  out.reserve(c.odometry.size());
  for (size_t i = 0; i < c.odometry.size(); ++i) {
    const OdometryMessage& o = c.odometry[i];
    if (o.frame != first.frame || o.child != first.child) {
      throw InputError({bag, 0, "header.frame_id"}, MessageWhere(topic, static_cast<long>(i), o.t) +
                                                        ": frames " + o.frame + " -> " + o.child +
                                                        " differ from the first message's " + first.frame +
                                                        " -> " + first.child);
    }
    // Composed only when needed: x * identity turns -0.0 into +0.0, and a
    // round trip should give back the file it started from.
    const bool same_frame = first.child == base_frame;
    out.push_back(
        {o.t, Pose2::FromIsometry3(same_frame ? o.odom_from_child : o.odom_from_child * child_from_base)});
  }
  return out;
}

std::vector<OdomSample> OdometryFromTf(const BagContents& c, const std::string& odom_frame,
                                       const std::string& base_frame, const std::string& bag,
                                       RosbagImportSummary* summary) {
  std::string why;
  const std::vector<double> stamps = c.tree.ChainStamps(odom_frame, base_frame, &why);
  if (stamps.empty()) {
    throw InputError({bag, 0, "--odom-frame"}, "no odometry: the bag has no nav_msgs/Odometry topic and " +
                                                   why +
                                                   " (give --odom-topic, or --odom-frame / --base-frame)");
  }
  std::vector<OdomSample> out;
  out.reserve(stamps.size());
  for (double t : stamps) {
    const auto odom_from_base = c.tree.At(odom_frame, base_frame, t);
    if (!odom_from_base) {
      ++summary->odometry_lookup_failures;
      continue;
    }
    out.push_back({t, Pose2::FromIsometry3(*odom_from_base)});
  }
  if (out.empty())
    throw InputError({bag, 0, "/tf"}, "no time at which " + odom_frame + " -> " + base_frame + " is known");
  return out;
}

template <typename T>
int SortByTime(std::vector<T>* items) {
  int out_of_order = 0;
  for (size_t i = 1; i < items->size(); ++i) out_of_order += (*items)[i].t < (*items)[i - 1].t;
  std::stable_sort(items->begin(), items->end(), [](const T& a, const T& b) { return a.t < b.t; });
  return out_of_order;
}

struct CameraResult {
  CameraMount mount;
  CameraModel model;
};

CameraResult ResolveCamera(const BagContents& c, const TopicChoice& choice, const std::string& base_frame,
                           const RosbagImportOptions& options, const std::string& bag,
                           RosbagImportSummary* summary) {
  CameraResult out;
  if (!options.camera_yaml.empty()) {
    out.model = ReadCameraYaml(options.camera_yaml);
  } else {
    if (!c.camera_info) throw InputError({bag, 0, ""}, "topic " + choice.camera_info + " has no messages");
    std::string why;
    out.model = CameraFromInfo(*c.camera_info, &why);
    if (!why.empty())
      throw InputError({bag, 0, "distortion_model"}, "topic " + choice.camera_info + ": " + why);
    if (c.camera_info_changes > 0) {
      summary->warnings.push_back(std::to_string(c.camera_info_changes) + " messages on " +
                                  choice.camera_info +
                                  " differ from the first; the first calibration is used");
    }
  }
  std::string frame = c.images.front().frame;
  if (frame.empty() && c.camera_info) frame = StripSlash(c.camera_info->header.frame_id);
  summary->camera_frame = frame;
  if (options.base_from_camera) {
    out.mount.base_from_camera = *options.base_from_camera;
    summary->camera_mount_source = "flag";
  } else {
    std::string why;
    const auto base_from_camera = c.tree.Latest(base_frame, frame, &why);
    if (!base_from_camera) {
      throw InputError({bag, 0, "--base-from-camera"},
                       "no transform " + base_frame + " -> " + frame + " (the frame of " + choice.image +
                           ") in /tf_static or /tf (frames: " + c.tree.FrameList() +
                           "): give it with --base-from-camera X,Y,Z,QX,QY,QZ,QW");
    }
    out.mount.base_from_camera = *base_from_camera;
    summary->camera_mount_source = "tf";
    // An optical frame looks along z with y down; a body frame (x forward) is a common mistake.
    if (base_from_camera->linear().col(1).z() > 0.5 ||
        std::abs(base_from_camera->linear().col(2).z()) > 0.9) {
      summary->warnings.push_back(
          "camera frame '" + frame +
          "' does not look like an optical frame (z forward, y down); check the mount");
    }
  }
  return out;
}

void FillScanSummary(const ScanGrid& grid, const LaserMount& mount, const std::vector<RawLaserScan>& raw,
                     RosbagImportSummary* s) {
  s->beams = grid.beams;
  s->angle_min_rad = grid.angle_min;
  s->angle_increment_rad = grid.angle_increment;
  s->angle_max_declared_rad = raw.front().angle_max;
  s->beam_grid_merged = grid.merged;
  float range_min = raw.front().range_min, range_max = raw.front().range_max;
  for (const RawLaserScan& r : raw) {
    range_min = std::min(range_min, r.range_min);
    range_max = std::max(range_max, r.range_max);
  }
  s->range_min_m = FloatAsDecimal(range_min);
  s->range_max_m = FloatAsDecimal(range_max);
  s->base_from_laser = mount.base_from_laser;
  s->laser_mount_source = mount.source;
  const double expected_max =
      raw.front().angle_min + raw.front().angle_increment * (raw.front().ranges.size() - 1);
  if (std::abs(expected_max - raw.front().angle_max) > 0.5 * raw.front().angle_increment) {
    s->warnings.push_back("the first scan's angle_max (" + std::to_string(raw.front().angle_max) +
                          ") disagrees with angle_min + (n-1) x increment (" + std::to_string(expected_max) +
                          "); the beams are placed by angle_min and angle_increment");
  }
  if (mount.mirrored)
    s->warnings.push_back("the laser is mounted upside down: beams reversed into the base frame");
}

// "survey" for survey.bag, survey.mcap, survey/ and survey/survey_0.db3's folder.
std::string BagName(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return fs::is_directory(p) ? p.filename().string() : p.stem().string();
}

void MarkTopicUses(const TopicChoice& choice, RosbagImportSummary* s) {
  for (BagTopic& t : s->topics) {
    if (t.topic == choice.scan)
      t.use = "scans";
    else if (t.topic == choice.odometry)
      t.use = "odometry";
    else if (t.topic == choice.groundtruth)
      t.use = "ground truth";
    else if (t.topic == choice.image)
      t.use = "images";
    else if (t.topic == choice.camera_info)
      t.use = "intrinsics";
    else if (std::find(choice.tf.begin(), choice.tf.end(), t.topic) != choice.tf.end())
      t.use = "transforms";
    else
      t.use = "skipped";
  }
}

}  // namespace

RosbagImportSummary ImportRosbag(const std::string& bag_path, const std::string& out_dir,
                                 const RosbagImportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  const std::unique_ptr<MessageSource> source = OpenMessageSource(bag_path);
  RosbagImportSummary summary;
  summary.format = source->FormatName();
  summary.topics = source->Topics();
  const TopicChoice choice = ChooseTopics(summary.topics, options, bag_path);
  MarkTopicUses(choice, &summary);

  AtomicDirectory out(out_dir, options.overwrite);
  const std::string staging = out.staging_path();
  BagContents c = ReadBag(*source, bag_path, choice, staging, options);
  for (const std::string& w : source->Warnings()) summary.warnings.push_back(w);
  summary.zero_stamps = c.zero_stamps;

  const ScanGrid grid = FindScanGrid(c.scans, bag_path, choice.scan);
  summary.base_frame = !options.base_frame.empty() ? StripSlash(options.base_frame)
                       : !c.odometry.empty()       ? c.odometry.front().child
                                                   : "base_link";
  summary.laser_frame = c.laser_frame;
  const LaserMount mount = ResolveLaserMount(c, summary.base_frame, choice.scan, options, bag_path);
  FillScanSummary(grid, mount, c.scans, &summary);
  RangeCounts counts;
  std::vector<Scan> scans = PlaceOnGrid(c.scans, grid, mount.mirrored, &counts);
  summary.no_return_readings = counts.no_return;
  summary.invalid_readings = counts.invalid;
  summary.out_of_order_scans = SortByTime(&scans);
  summary.scans = static_cast<int>(scans.size());
  summary.duration_s = scans.back().t - scans.front().t;

  const std::string odom_frame = options.odom_frame.empty() ? "odom" : StripSlash(options.odom_frame);
  std::vector<OdomSample> odometry =
      choice.odometry.empty() ? OdometryFromTf(c, odom_frame, summary.base_frame, bag_path, &summary)
                              : OdometryFromTopic(c, summary.base_frame, choice.odometry, bag_path);
  SortByTime(&odometry);
  summary.odom_source =
      choice.odometry.empty() ? "tf " + odom_frame + " -> " + summary.base_frame : choice.odometry;
  summary.odometry_samples = static_cast<int>(odometry.size());

  DatasetInfo info;
  info.name = options.name.empty() ? BagName(bag_path) : options.name;
  info.drive = DriveType::kDiff;
  const ScanGrid dataset_grid = mount.mirrored ? MirrorGrid(grid) : grid;
  info.laser = {mount.base_from_laser,        mount.height_m,     dataset_grid.angle_min,
                dataset_grid.angle_increment, dataset_grid.beams, summary.range_min_m,
                summary.range_max_m};
  if (options.tag_size_m > 0.0) info.tags = TagSpec{options.tag_family, options.tag_size_m};
  std::optional<CameraModel> camera;
  if (!c.images.empty()) {
    CameraResult resolved = ResolveCamera(c, choice, summary.base_frame, options, bag_path, &summary);
    info.camera = resolved.mount;
    camera = resolved.model;
    summary.image_topic = choice.image;
    summary.camera_info_topic = options.camera_yaml.empty() ? choice.camera_info : options.camera_yaml;
  }
  summary.images = static_cast<int>(c.images.size());
  summary.image_encoding = c.image_encoding;
  summary.scan_topic = choice.scan;

  WriteDatasetInfo(staging + "/dataset.yaml", info);
  WriteOdometry(staging + "/odom.csv", odometry);
  WriteScans(staging + "/scans.csv", scans, grid.beams);
  if (!c.groundtruth.empty()) {
    SortByTime(&c.groundtruth);
    WriteTum(staging + "/groundtruth.tum", c.groundtruth);
    summary.groundtruth_topic = choice.groundtruth;
    summary.groundtruth_samples = static_cast<int>(c.groundtruth.size());
  }
  if (camera) {
    SortByTime(&c.images);
    std::vector<ImageRecord> index;
    for (const ImageEntry& e : c.images) index.push_back({e.t, e.file});
    WriteImageIndex(staging + "/images.csv", index);
    WriteCameraYaml(staging + "/camera.yaml", *camera);
  }
  Dataset::Load(staging);  // What was written reads back, or nothing appears.
  out.Commit();
  return summary;
}

std::string RosbagImportOptions::Check() const {
  if (base_from_laser && !(std::isfinite(base_from_laser->x) && std::isfinite(base_from_laser->y) &&
                           std::isfinite(base_from_laser->yaw))) {
    return "--base-from-laser must be three finite numbers";
  }
  if (laser_height_m && !std::isfinite(*laser_height_m)) return "--laser-height must be finite";
  if (!(tag_size_m >= 0.0) || !std::isfinite(tag_size_m)) return "--tag-size must be >= 0";
  if (threads < 0) return "--threads must be >= 0";
  if (!odom_topic.empty() && !odom_frame.empty()) return "--odom-topic and --odom-frame exclude each other";
  return "";
}

}  // namespace twintag::rosbag_io
