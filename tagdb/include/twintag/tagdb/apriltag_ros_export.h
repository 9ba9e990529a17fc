#pragma once
// The tag database for the ROS 1 apriltag_ros package (continuous_detector):
//   tags.yaml      standalone tags (frames tag_N_detected) and one bundle,
//                  `map_detected`, whose layout is every tag's map_from_tag:
//                  a camera that sees any of them gets camera_from_map directly
//   settings.yaml  the detector settings (family, threads, decimation)
//   tags.launch    static transforms map -> tag_N, the surveyed tag frames
// apriltag_ros's tag frame (x right, y up, z out of the face; corners at
// (+-s/2, +-s/2) in detector order, see addObjectPoints) is twintag's, so the
// layout is map_from_tag as is. The detection frames carry a suffix so they do
// not fight the static tag_N frames for a parent in tf.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "twintag/tagdb/tag_database.h"

namespace twintag::tagdb {

struct AprilTagRosExportOptions {
  std::string bundle_name = "map_detected";
  std::string map_frame = "map";
  int threads = 2;
  double decimate = 1.0;
  bool overwrite = false;

  std::string Check() const;
};

// One bundle member as apriltag_ros reads it.
struct BundleMember {
  int id = 0;
  double size = 0.0;
  double x = 0.0, y = 0.0, z = 0.0;
  double qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0;
};

std::vector<BundleMember> BundleLayout(const TagDatabase& database);

// A member's corners in the bundle frame, as apriltag_ros places them
// (T_oi * (+-s/2, +-s/2, 0)), in detector order.
std::array<Eigen::Vector3d, 4> BundleCorners(const BundleMember& member);

// Writes DIR/tags.yaml, settings.yaml, tags.launch atomically (the folder
// appears only when complete). Throws InputError / JobError.
void ExportAprilTagRos(const TagDatabase& database, const std::string& out_dir,
                       const AprilTagRosExportOptions& options);

}  // namespace twintag::tagdb
