#include "twintag/rosbag_io/bag_export.h"

#include "bag_writers.h"
#include "twintag/common/errors.h"

namespace twintag::rosbag_io {

std::string RosbagExportOptions::Check() const {
  if (format == BagFormat::kRos1) {
    if (compression == BagCompression::kZstd)
      return "--compression zstd is for MCAP (ROS 1 bags: none, lz4, bz2)";
  } else if (format == BagFormat::kMcap) {
    if (compression == BagCompression::kBz2)
      return "--compression bz2 is for ROS 1 bags (MCAP: none, zstd, lz4)";
  } else if (compression_given && compression != BagCompression::kNone) {
    return "a sqlite3 bag is not compressed (--compression none, or --format mcap)";
  }
  return "";
}

RosbagExportSummary ExportRosbag(const std::string& dataset_dir, const std::string& bag_path,
                                 const RosbagExportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "--compression"}, why);
  if (options.format == BagFormat::kRos1) {
#ifdef TWINTAG_WITH_ROS
    return ExportRos1(dataset_dir, bag_path, options);
#else
    throw InputError({"", 0, "--format"},
                     "ROS 1 bags need a twintag built with ROS 1 (TWINTAG_WITH_ROS=ON); "
                     "--format mcap or sqlite3 write ROS 2 bags without it");
#endif
  }
  return ExportRos2(dataset_dir, bag_path, options);
}

}  // namespace twintag::rosbag_io
