#pragma once
// The export of each bag format from DatasetMessages. Private.

#include <string>

#include "twintag/rosbag_io/bag_export.h"

namespace twintag::rosbag_io {

#ifdef TWINTAG_WITH_ROS
RosbagExportSummary ExportRos1(const std::string& dataset_dir, const std::string& bag_path,
                               const RosbagExportOptions& options);
#endif
RosbagExportSummary ExportRos2(const std::string& dataset_dir, const std::string& bag_path,
                               const RosbagExportOptions& options);

}  // namespace twintag::rosbag_io
