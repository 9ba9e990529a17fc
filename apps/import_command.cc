#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "commands.h"
#include "twintag/common/angles.h"
#include "twintag/mapping/carmen_import.h"
#include "twintag/rosbag_io/bag_import.h"

namespace twintag::apps {

namespace {

struct RosbagFlags {
  std::string bag, out;
  std::vector<double> base_from_laser, base_from_camera;
  double laser_height = std::numeric_limits<double>::quiet_NaN();
  rosbag_io::RosbagImportOptions options;
  bool quiet = false;
};

void AddRosbagCommand(CLI::App& app, RosbagFlags* f) {
  CLI::App* rosbag = app.add_subcommand("rosbag",
                                        "ROS 1 bag, rosbag2 folder, .mcap or .db3: LaserScan, Odometry or "
                                        "tf, tf_static, Image/CompressedImage, "
                                        "CameraInfo");
  rosbag_io::RosbagImportOptions& o = f->options;
  rosbag->add_option("bag", f->bag, "the recording: a ROS 1 .bag, a rosbag2 folder, a .mcap or a .db3")
      ->required();
  rosbag->add_option("--out", f->out, "dataset folder to write")->required();
  rosbag->add_option("--scan-topic", o.scan_topic, "sensor_msgs/LaserScan topic (default: the only one)");
  rosbag->add_option("--odom-topic", o.odom_topic,
                     "nav_msgs/Odometry topic (default: the only one, else tf)");
  rosbag->add_option("--odom-frame", o.odom_frame,
                     "odometry from the tf chain ODOM_FRAME -> base (default odom)");
  rosbag->add_option("--base-frame", o.base_frame,
                     "robot frame (default: the odometry's child frame, else base_link)");
  rosbag->add_option(
      "--groundtruth-topic", o.groundtruth_topic,
      "nav_msgs/Odometry of the true pose -> groundtruth.tum (default: /ground_truth if present)");
  rosbag->add_option("--image-topic", o.image_topic, "sensor_msgs/Image or CompressedImage topic");
  rosbag->add_option("--camera-info-topic", o.camera_info_topic, "sensor_msgs/CameraInfo topic");
  rosbag->add_option("--camera-yaml", o.camera_yaml, "intrinsics (camera.yaml) instead of CameraInfo");
  rosbag->add_flag("--no-images", o.no_images, "ignore every camera topic");
  rosbag->add_option("--base-from-laser", f->base_from_laser, "laser mount X,Y,YAW (m, rad) instead of tf")
      ->delimiter(',')
      ->expected(3);
  rosbag->add_option("--laser-height", f->laser_height,
                     "scan plane above the floor, m (default: from tf, else 0.3)");
  rosbag
      ->add_option("--base-from-camera", f->base_from_camera,
                   "camera optical frame X,Y,Z,QX,QY,QZ,QW instead of tf")
      ->delimiter(',')
      ->expected(7);
  rosbag->add_option("--tag-size", o.tag_size_m,
                     "tag size (black square edge, m): writes the dataset's tags block");
  rosbag->add_option("--tag-family", o.tag_family, "tag family with --tag-size (default tag36h11)");
  rosbag->add_option("--name", o.name, "dataset name (default: the bag's file name)");
  rosbag->add_option("--threads", o.threads, "image writer threads (default: all cores)");
  rosbag->add_flag("--overwrite", o.overwrite, "replace an existing output folder");
  rosbag->add_flag("--quiet", f->quiet, "no progress bar");
}

void PrintRosbagSummary(const RosbagFlags& f, const rosbag_io::RosbagImportSummary& s) {
  std::printf("imported %s (%s) into %s\n  topics:\n", f.bag.c_str(), s.format.c_str(), f.out.c_str());
  for (const rosbag_io::BagTopic& t : s.topics) {
    std::printf("    %-32s %-28s %7ld  %s\n", t.topic.c_str(), t.type.c_str(), t.messages, t.use.c_str());
  }
  std::printf("  %d scans from %s over %.1f s (%d out of order, sorted by stamp; %d without a stamp)\n",
              s.scans, s.scan_topic.c_str(), s.duration_s, s.out_of_order_scans, s.zero_stamps);
  std::printf(
      "  beams as the bag declares them: %d, angle_min %.4f deg, increment %.6f deg (pi/%.3f), angle_max "
      "%.4f deg%s\n",
      s.beams, DegFromRad(s.angle_min_rad), DegFromRad(s.angle_increment_rad), kPi / s.angle_increment_rad,
      DegFromRad(s.angle_max_declared_rad),
      s.beam_grid_merged ? " (several angle_min: placed on one grid)" : "");
  std::printf(
      "  range %.3f..%.3f m; %ld no-return readings (+Inf, range_max or beyond), %ld invalid (NaN, -Inf, 0, "
      "below range_min)\n",
      s.range_min_m, s.range_max_m, s.no_return_readings, s.invalid_readings);
  std::printf("  laser frame %s in %s at (%.3f, %.3f, %.2f deg), from %s\n", s.laser_frame.c_str(),
              s.base_frame.c_str(), s.base_from_laser.x, s.base_from_laser.y,
              DegFromRad(s.base_from_laser.yaw), s.laser_mount_source.c_str());
  std::printf("  %d odometry samples from %s", s.odometry_samples, s.odom_source.c_str());
  if (s.odometry_lookup_failures > 0)
    std::printf(" (%d stamps outside the tf data skipped)", s.odometry_lookup_failures);
  std::printf("\n");
  if (s.groundtruth_samples > 0) {
    std::printf("  %d ground-truth poses from %s\n", s.groundtruth_samples, s.groundtruth_topic.c_str());
  }
  if (s.images > 0) {
    std::printf("  %d images (%s) from %s, intrinsics from %s, camera frame %s (mount from %s)\n", s.images,
                s.image_encoding.c_str(), s.image_topic.c_str(), s.camera_info_topic.c_str(),
                s.camera_frame.c_str(), s.camera_mount_source.c_str());
  } else {
    std::printf("  no camera\n");
  }
  for (const std::string& w : s.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace

int RunImport(int argc, char** argv) {
  CLI::App app{"Import a recording into a twintag dataset", "twintag import"};
  app.require_subcommand(1);
  CLI::App* carmen = app.add_subcommand(
      "carmen", "CARMEN log (.clf/.log, optionally .gz): ODOM, FLASER, RLASER, ROBOTLASER1");
  std::string log, out, laser = "auto";
  mapping::CarmenImportOptions options;
  carmen->add_option("log", log, "the CARMEN log")->required();
  carmen->add_option("--out", out, "dataset folder to write")->required();
  carmen
      ->add_option("--laser", laser, "which laser: auto (FLASER, else ROBOTLASER1), front, rear, robotlaser")
      ->check(CLI::IsMember({"auto", "front", "rear", "robotlaser"}));
  carmen->add_flag("--skip-bad-lines", options.skip_bad_lines,
                   "warn about and count malformed lines instead of failing");
  carmen->add_option("--range-max", options.range_max_m,
                     "readings at or above this are no return (default: detect)");
  carmen->add_option("--name", options.name, "dataset name (default: the log's file name)");
  carmen->add_flag("--overwrite", options.overwrite, "replace an existing output folder");
  RosbagFlags bag_flags;
  AddRosbagCommand(app, &bag_flags);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (app.got_subcommand("rosbag")) {
    RosbagFlags& f = bag_flags;
    if (!f.base_from_laser.empty())
      f.options.base_from_laser = Pose2(f.base_from_laser[0], f.base_from_laser[1], f.base_from_laser[2]);
    if (!std::isnan(f.laser_height)) f.options.laser_height_m = f.laser_height;
    f.options.progress = !f.quiet;
    return GuardedRun("import", [&]() {
      if (!f.base_from_camera.empty()) {
        const auto& v = f.base_from_camera;
        if (Eigen::Vector4d(v[3], v[4], v[5], v[6]).norm() < 1e-9) {
          throw InputError({"", 0, "--base-from-camera"}, "the quaternion is zero");
        }
        f.options.base_from_camera =
            IsometryFromTranslationQuaternion({v[0], v[1], v[2]}, Eigen::Vector4d(v[3], v[4], v[5], v[6]));
      }
      PrintRosbagSummary(f, rosbag_io::ImportRosbag(f.bag, f.out, f.options));
      return kExitOk;
    });
  }
  if (laser == "front") options.laser = mapping::CarmenLaser::kFront;
  if (laser == "rear") options.laser = mapping::CarmenLaser::kRear;
  if (laser == "robotlaser") options.laser = mapping::CarmenLaser::kRobotLaser;
  return GuardedRun("import", [&]() {
    const mapping::CarmenImportSummary s = mapping::ImportCarmen(log, out, options);
    for (const std::string& warning : s.warnings)
      std::fprintf(stderr, "warning: skipped %s\n", warning.c_str());
    std::printf("imported %s into %s\n", log.c_str(), out.c_str());
    std::printf("  %d %s scans of %d beams over %.1f s (%d out of order in the file, sorted by time)\n",
                s.scans, s.laser_message.c_str(), s.beams, s.duration_s, s.out_of_order_scans);
    if (s.beam_subdivision > 1) {
      std::printf(
          "  start angles move by 1/%d of the beam step: one grid of that step, each scan on every %dth "
          "beam (the others not measured)\n",
          s.beam_subdivision, s.beam_subdivision);
    }
    std::printf("  %d odometry samples; range_max %.2f m (%ld no-return readings)\n", s.odometry_lines,
                s.range_max_m, s.no_return_readings);
    std::printf("  %d lines skipped as malformed, %d lines of other messages ignored\n", s.skipped_lines,
                s.ignored_lines);
    std::printf("wrote:\n  %s/dataset.yaml\n  %s/odom.csv\n  %s/scans.csv\n  %s/scan_odom.csv\n", out.c_str(),
                out.c_str(), out.c_str(), out.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
