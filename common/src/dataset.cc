#include "twintag/common/dataset.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/csv.h"
#include "twintag/common/files.h"

namespace twintag {

namespace fs = std::filesystem;

const char* DriveTypeName(DriveType drive) { return drive == DriveType::kOmni ? "omni" : "diff"; }

std::string LaserSpec::Validate() const {
  if (beams <= 0) return "beams must be positive";
  if (!(angle_increment_rad > 0.0) || !std::isfinite(angle_increment_rad)) {
    return "angle_increment must be positive";
  }
  if (!std::isfinite(angle_min_rad)) return "angle_min must be finite";
  if (angle_increment_rad * (beams - 1) > 2.0 * kPi + 1e-9) return "the beams span more than 360 degrees";
  if (!(range_min_m >= 0.0)) return "range_min must be >= 0";
  if (!(range_max_m > range_min_m) || !std::isfinite(range_max_m)) return "range_max must exceed range_min";
  if (!std::isfinite(height_m)) return "height must be finite";
  return "";
}

namespace {

Pose2 ReadPose2(const ConfigNode& node, const std::string& key) {
  const std::vector<double> v = node.GetDoubles(key, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace

Eigen::Isometry3d ReadPose3(const ConfigNode& node, const std::string& key) {
  const std::vector<double> v = node.GetDoubles(key, 7);
  try {
    return IsometryFromTranslationQuaternion({v[0], v[1], v[2]}, {v[3], v[4], v[5], v[6]});
  } catch (const std::invalid_argument&) {
    node.Fail(key, "quaternion has zero norm");
  }
}

DatasetInfo ReadDatasetInfo(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  const std::string format = root.GetString("format");
  if (format != kDatasetFormat) root.Fail("format", "expected 'twintag-dataset', got '" + format + "'");
  const int version = root.GetInt("version");
  if (version != kDatasetVersion) {
    root.Fail("version", "unsupported version " + std::to_string(version) + " (this build reads version 1)");
  }
  DatasetInfo info;
  info.name = root.GetString("name");

  const ConfigNode robot = root.Child("robot");
  const std::string drive = robot.GetString("drive");
  if (drive == "omni") {
    info.drive = DriveType::kOmni;
  } else if (drive == "diff") {
    info.drive = DriveType::kDiff;
  } else {
    robot.Fail("drive", "expected omni or diff, got '" + drive + "'");
  }
  robot.CheckAllKeysUsed();

  const ConfigNode laser = root.Child("laser");
  info.laser.base_from_laser = ReadPose2(laser, "base_from_laser");
  info.laser.height_m = laser.GetDouble("height");
  info.laser.angle_min_rad = laser.GetDouble("angle_min");
  info.laser.angle_increment_rad = laser.GetDouble("angle_increment");
  info.laser.beams = laser.GetInt("beams");
  info.laser.range_min_m = laser.GetDouble("range_min");
  info.laser.range_max_m = laser.GetDouble("range_max");
  laser.CheckAllKeysUsed();
  if (info.laser.beams <= 0) laser.Fail("beams", "must be positive");
  if (!(info.laser.angle_increment_rad > 0.0)) laser.Fail("angle_increment", "must be positive");
  if (!(info.laser.range_min_m >= 0.0)) laser.Fail("range_min", "must be >= 0");
  if (!(info.laser.range_max_m > info.laser.range_min_m)) laser.Fail("range_max", "must exceed range_min");
  if (const std::string why = info.laser.Validate(); !why.empty()) laser.Fail("", why);

  if (const auto camera = root.OptionalChild("camera")) {
    CameraMount mount;
    mount.intrinsics_file = camera->GetString("intrinsics");
    mount.base_from_camera = ReadPose3(*camera, "base_from_camera");
    camera->CheckAllKeysUsed();
    info.camera = mount;
  }
  if (const auto tags = root.OptionalChild("tags")) {
    TagSpec spec;
    spec.family = tags->GetString("family");
    spec.size_m = tags->GetDouble("size");
    if (!(spec.size_m > 0.0)) tags->Fail("size", "must be positive");
    tags->CheckAllKeysUsed();
    info.tags = spec;
  }
  root.CheckAllKeysUsed();
  return info;
}

std::vector<OdomSample> ReadOdometry(const std::string& path) {
  CsvReader reader(path, {"t", "x", "y", "yaw"});
  std::vector<OdomSample> out;
  while (reader.Next()) {
    OdomSample s;
    s.t = reader.Timestamp(0);
    s.odom_from_base = {reader.Double(1), reader.Double(2), reader.Double(3)};
    out.push_back(s);
  }
  return out;
}

std::vector<Scan> ReadScans(const std::string& path, int expected_beams) {
  std::vector<std::string> header{"t"};
  for (int i = 0; i < expected_beams; ++i) header.push_back("r" + std::to_string(i));
  CsvReader reader(path, header);
  std::vector<Scan> out;
  while (reader.Next()) {
    Scan s;
    s.t = reader.Timestamp(0);
    s.ranges_m.resize(expected_beams);
    for (int i = 0; i < expected_beams; ++i) {
      const double r = reader.Double(i + 1, NonFinite::kAllowInfNan);
      if (r < 0.0 || r == -INFINITY) reader.Fail(i + 1, "negative range");
      s.ranges_m[i] = static_cast<float>(r);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ImageRecord> ReadImageIndex(const std::string& path, const std::string& dataset_dir,
                                        bool check_files) {
  CsvReader reader(path, {"t", "file"});
  std::vector<ImageRecord> out;
  while (reader.Next()) {
    ImageRecord r;
    r.t = reader.Timestamp(0);
    r.file = reader.String(1);
    if (r.file.empty()) reader.Fail(1, "empty file name");
    if (fs::path(r.file).is_absolute()) reader.Fail(1, "file must be relative to the dataset folder");
    if (check_files && !IsRegularFile((fs::path(dataset_dir) / r.file).string())) {
      reader.Fail(1, "image file '" + r.file + "' does not exist");
    }
    out.push_back(r);
  }
  return out;
}

void WriteDatasetInfo(const std::string& path, const DatasetInfo& info) {
  std::ostringstream out;
  out.precision(15);  // Bearings of hundreds of beams must round-trip.
  const LaserSpec& l = info.laser;
  out << "format: " << kDatasetFormat << "\n"
      << "version: " << kDatasetVersion << "\n"
      << "name: " << info.name << "\n"
      << "robot: {drive: " << DriveTypeName(info.drive) << "}\n"
      << "laser:\n"
      << "  base_from_laser: [" << l.base_from_laser.x << ", " << l.base_from_laser.y << ", "
      << l.base_from_laser.yaw << "]\n"
      << "  height: " << l.height_m << "\n"
      << "  angle_min: " << l.angle_min_rad << "\n"
      << "  angle_increment: " << l.angle_increment_rad << "\n"
      << "  beams: " << l.beams << "\n"
      << "  range_min: " << l.range_min_m << "\n"
      << "  range_max: " << l.range_max_m << "\n";
  if (info.camera) {
    const Eigen::Vector3d t = info.camera->base_from_camera.translation();
    const Eigen::Quaterniond q(info.camera->base_from_camera.linear());
    out << "camera:\n"
        << "  intrinsics: " << info.camera->intrinsics_file << "\n"
        << "  base_from_camera: [" << t.x() << ", " << t.y() << ", " << t.z() << ", " << q.x() << ", "
        << q.y() << ", " << q.z() << ", " << q.w() << "]\n";
  }
  if (info.tags) out << "tags: {family: " << info.tags->family << ", size: " << info.tags->size_m << "}\n";
  WriteStringAtomically(path, out.str());
}

void WriteOdometry(const std::string& path, const std::vector<OdomSample>& odometry) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "t,x,y,yaw\n";
    char buffer[128];
    for (const OdomSample& s : odometry) {
      std::snprintf(buffer, sizeof(buffer), "%.6f,%.6f,%.6f,%.7f\n", s.t, s.odom_from_base.x,
                    s.odom_from_base.y, s.odom_from_base.yaw);
      out << buffer;
    }
  });
}

void WriteScans(const std::string& path, const std::vector<Scan>& scans, int beams) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    std::string line = "t";
    for (int i = 0; i < beams; ++i) line += ",r" + std::to_string(i);
    out << line << "\n";
    char buffer[32];
    for (const Scan& s : scans) {
      if (static_cast<int>(s.ranges_m.size()) != beams) {
        throw JobError("scan at t=" + std::to_string(s.t) + " has " + std::to_string(s.ranges_m.size()) +
                       " ranges, expected " + std::to_string(beams));
      }
      std::snprintf(buffer, sizeof(buffer), "%.6f", s.t);
      line = buffer;
      for (float r : s.ranges_m) {
        if (std::isnan(r)) {
          line += ",nan";
        } else if (std::isinf(r)) {
          line += ",inf";
        } else {
          std::snprintf(buffer, sizeof(buffer), ",%.4f", r);
          line += buffer;
        }
      }
      out << line << "\n";
    }
  });
}

void WriteImageIndex(const std::string& path, const std::vector<ImageRecord>& images) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "t,file\n";
    char buffer[64];
    for (const ImageRecord& r : images) {
      std::snprintf(buffer, sizeof(buffer), "%.6f,", r.t);
      out << buffer << r.file << "\n";
    }
  });
}

std::string Dataset::PathOf(const std::string& relative) const {
  return (fs::path(directory) / relative).string();
}

Dataset Dataset::Load(const std::string& directory) {
  Dataset d;
  d.directory = directory;
  if (!IsDirectory(directory)) throw InputError({directory, 0, ""}, "dataset folder does not exist");
  d.info = ReadDatasetInfo(d.PathOf("dataset.yaml"));
  d.odometry = ReadOdometry(d.PathOf("odom.csv"));
  d.scans = ReadScans(d.PathOf("scans.csv"), d.info.laser.beams);
  if (d.info.camera) {
    d.camera = ReadCameraYaml(d.PathOf(d.info.camera->intrinsics_file));
    d.images = ReadImageIndex(d.PathOf("images.csv"), directory, /*check_files=*/true);
  }
  if (PathExists(d.PathOf("groundtruth.tum"))) {
    try {
      d.groundtruth = ReadTum(d.PathOf("groundtruth.tum"));
    } catch (const InputError& e) {
      d.groundtruth_error = e.what();
    }
  }
  if (PathExists(d.PathOf("scan_odom.csv"))) {
    const std::string path = d.PathOf("scan_odom.csv");
    d.scan_odometry = ReadOdometry(path);
    if (d.scan_odometry->size() != d.scans.size()) {
      throw InputError({path, 0, ""}, "has " + std::to_string(d.scan_odometry->size()) +
                                          " rows but scans.csv has " + std::to_string(d.scans.size()));
    }
    for (size_t i = 0; i < d.scans.size(); ++i) {
      if ((*d.scan_odometry)[i].t != d.scans[i].t) {
        throw InputError({path, static_cast<int>(i) + 2, "t"},
                         "does not match the timestamp of scan " + std::to_string(i) + " in scans.csv");
      }
    }
  }
  return d;
}

}  // namespace twintag
