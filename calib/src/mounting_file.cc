#include "twintag/calib/mounting_file.h"

#include <cstdio>

#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/dataset.h"

namespace twintag::calib {
namespace {

std::string PoseList(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  char text[256];
  std::snprintf(text, sizeof(text), "[%.6f, %.6f, %.6f, %.9f, %.9f, %.9f, %.9f]", t.x(), t.y(), t.z(), q.x(),
                q.y(), q.z(), q.w());
  return text;
}

}  // namespace

void WriteMountingFile(const std::string& path, const HandEyeSummary& s) {
  char text[2048];
  std::snprintf(
      text, sizeof(text),
      "# twintag calibrate extrinsics: where the camera's optical frame sits on the rig.\n"
      "# base_from_camera is a dataset's camera.base_from_camera (x y z qx qy qz qw).\n"
      "base_from_camera: %s\n"
      "base_from_camera_sigma:\n  translation_m: [%.6f, %.6f, %.6f]\n  rotation_deg: [%.4f, %.4f, %.4f]\n"
      "target_from_grid: %s\n"
      "rms_px: %.4f\nviews_used: %d\ncorners_used: %d\n"
      "pairs: %d\nmedian_rotation_error_deg: %.4f\np90_rotation_error_deg: %.4f\n"
      "median_translation_error_m: %.5f\n",
      PoseList(s.base_from_camera).c_str(), s.translation_sigma_m.x(), s.translation_sigma_m.y(),
      s.translation_sigma_m.z(), s.rotation_sigma_deg.x(), s.rotation_sigma_deg.y(), s.rotation_sigma_deg.z(),
      PoseList(s.target_from_grid).c_str(), s.rms_px, s.views_used, s.corners_used, s.pairs,
      s.median_rotation_error_deg, s.p90_rotation_error_deg, s.median_translation_error_m);
  WriteStringAtomically(path, text);
}

Eigen::Isometry3d ReadBaseFromCamera(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  const Eigen::Isometry3d base_from_camera = ReadPose3(root, "base_from_camera");
  // The fit's record: read only to be accepted, so a misspelt key still fails.
  for (const char* key :
       {"base_from_camera_sigma", "target_from_grid", "rms_px", "views_used", "corners_used", "pairs",
        "median_rotation_error_deg", "p90_rotation_error_deg", "median_translation_error_m"}) {
    root.MarkUsed(key);
  }
  root.CheckAllKeysUsed();
  return base_from_camera;
}

}  // namespace twintag::calib
