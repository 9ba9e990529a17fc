#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.h"
#include "twintag/rosbag_io/bag_export.h"
#include "twintag/tagdb/apriltag_ros_export.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::apps {

namespace {

int RunAprilTagRos(const std::string& tagdb_path, const std::string& out,
                   const tagdb::AprilTagRosExportOptions& options) {
  return GuardedRun("export", [&]() {
    const tagdb::TagDatabase database = tagdb::ReadTagDatabase(tagdb_path);
    tagdb::ExportAprilTagRos(database, out, options);
    std::printf("exported %zu tags of %s for apriltag_ros into %s\n", database.tags.size(),
                tagdb_path.c_str(), out.c_str());
    std::printf(
        "wrote:\n  %s/tags.yaml     (standalone tags + bundle '%s' in the %s frame)\n"
        "  %s/settings.yaml\n  %s/tags.launch   (static transforms %s -> tag_N)\n",
        out.c_str(), options.bundle_name.c_str(), options.map_frame.c_str(), out.c_str(), out.c_str(),
        options.map_frame.c_str());
    return kExitOk;
  });
}

}  // namespace

int RunExport(int argc, char** argv) {
  CLI::App app{"Export twintag data for ROS", "twintag export"};
  app.require_subcommand(1);

  CLI::App* rosbag = app.add_subcommand(
      "rosbag", "a dataset as a ROS 1 bag or a ROS 2 recording (/scan, /odom, /tf, /tf_static, camera)");
  std::string dataset, bag, compression, format = "ros1", distro = "jazzy";
  bool compressed_images = false, overwrite = false, quiet = false;
  rosbag->add_option("dataset", dataset, "dataset folder")->required();
  rosbag->add_option("--out", bag, "bag file (ros1) or rosbag2 folder (mcap, sqlite3) to write")->required();
  rosbag
      ->add_option("--format", format, "ros1 (default), mcap (Jazzy's default storage) or sqlite3 (Humble's)")
      ->check(CLI::IsMember({"ros1", "mcap", "sqlite3"}));
  rosbag->add_option("--distro", distro, "ROS 2 distro to play it: jazzy (default; type hashes) or humble")
      ->check(CLI::IsMember({"humble", "jazzy"}));
  rosbag->add_flag("--compressed-images", compressed_images,
                   "/camera/image_raw/compressed with the image files' bytes instead of raw images");
  rosbag
      ->add_option("--compression", compression,
                   "chunk compression: ros1 none (default), lz4, bz2; mcap zstd (default), lz4, none")
      ->check(CLI::IsMember({"none", "lz4", "bz2", "zstd"}));
  rosbag->add_flag("--overwrite", overwrite, "replace an existing bag");
  rosbag->add_flag("--quiet", quiet, "no progress bar");

  CLI::App* apriltag = app.add_subcommand(
      "apriltag-ros", "a tag database for apriltag_ros (tags.yaml, settings.yaml, launch)");
  std::string tagdb_path, out;
  tagdb::AprilTagRosExportOptions tag_options;
  apriltag->add_option("tagdb", tagdb_path, "tag database (twintag-tagdb YAML)")->required();
  apriltag->add_option("--out", out, "folder to write")->required();
  apriltag->add_option("--bundle-name", tag_options.bundle_name, "the bundle's frame (default map_detected)");
  apriltag->add_option("--map-frame", tag_options.map_frame, "parent of the static tag frames (default map)");
  apriltag->add_option("--threads", tag_options.threads, "tag_threads (default 2)");
  apriltag->add_option("--decimate", tag_options.decimate, "tag_decimate (default 1)");
  apriltag->add_flag("--overwrite", tag_options.overwrite, "replace an existing folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (app.got_subcommand("apriltag-ros")) return RunAprilTagRos(tagdb_path, out, tag_options);
  rosbag_io::RosbagExportOptions options;
  options.compressed_images = compressed_images;
  options.overwrite = overwrite;
  options.progress = !quiet;
  if (format == "mcap") options.format = rosbag_io::BagFormat::kMcap;
  if (format == "sqlite3") options.format = rosbag_io::BagFormat::kSqlite3;
  options.distro = distro == "humble" ? rosbag_io::BagDistro::kHumble : rosbag_io::BagDistro::kJazzy;
  options.compression_given = !compression.empty();
  if (compression == "lz4") options.compression = rosbag_io::BagCompression::kLz4;
  if (compression == "bz2") options.compression = rosbag_io::BagCompression::kBz2;
  if (compression == "zstd") options.compression = rosbag_io::BagCompression::kZstd;
  return GuardedRun("export", [&]() {
    const rosbag_io::RosbagExportSummary s = rosbag_io::ExportRosbag(dataset, bag, options);
    std::printf("exported %s into %s (%s, %.1f MB, %.3f..%.3f s)\n", dataset.c_str(), bag.c_str(),
                format.c_str(), s.bytes / 1e6, s.start_s, s.end_s);
    for (const auto& t : s.topics)
      std::printf("  %-32s %-28s %7ld\n", t.topic.c_str(), t.type.c_str(), t.messages);
    return kExitOk;
  });
}

}  // namespace twintag::apps
