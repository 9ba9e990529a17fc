#pragma once
// Where a camera sits on a tracked rig (hand-eye). The rig's poses
// world_from_base come from motion capture (or any trajectory); each board
// view gives camera_from_grid. With the board still (or tracked as
// world_from_target), every view must satisfy
//   camera_from_grid = (world_from_base * base_from_camera)^-1 * world_from_target * target_from_grid,
// so base_from_camera and target_from_grid are fitted to every corner of
// every view (Ceres, from OpenCV's Park-Martin solution).

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "twintag/calib/board_views.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/enum_names.h"
#include "twintag/common/trajectory.h"

namespace twintag::calib {

struct HandEyeOptions {
  double max_pose_gap_s = 0.1;  // Interpolation only between samples this close.
  int min_corners_per_view = 16;
  double outlier_sigmas = 4.0;
  double min_outlier_px = 0.5;
  int min_views = 4;
  // The rig's poses constrain the intrinsics far better than the board
  // alone: refine them (and the distortion) in the same adjustment.
  bool refine_intrinsics = false;
  std::string Check() const;
};

enum class HandEyeStatus { kSolved, kTooFewViews, kFailed };
inline constexpr EnumName<HandEyeStatus> kHandEyeStatusNames[] = {
    {HandEyeStatus::kSolved, "solved"},
    {HandEyeStatus::kTooFewViews, "too_few_views"},
    {HandEyeStatus::kFailed, "failed"},
};
inline const char* HandEyeStatusName(HandEyeStatus status) { return NameOf(kHandEyeStatusNames, status); }

struct HandEyeView {
  std::string file;
  double t = 0.0;
  bool used = false;
  std::string why;  // Why not, if not used.
  int corners = 0;
  double rms_px = 0.0;      // Against the joint fit.
  double pnp_rms_px = 0.0;  // Of the view's own pose (the board alone).
};

struct HandEyeSummary {
  HandEyeStatus status = HandEyeStatus::kFailed;
  std::string message;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d target_from_grid = Eigen::Isometry3d::Identity();  // world_from_grid with a still board.
  Eigen::Vector3d translation_sigma_m = Eigen::Vector3d::Zero();  // base_from_camera, 1 sigma, base axes.
  Eigen::Vector3d rotation_sigma_deg = Eigen::Vector3d::Zero();
  CameraModel camera;  // As given, or refined (refine_intrinsics).
  double rms_px = 0.0;
  int views_used = 0;
  int corners_used = 0;
  // Relative rotation between every pair of used views, from the board
  // (each view's own pose) against the rig's poses through base_from_camera.
  double median_rotation_error_deg = 0.0;
  double p90_rotation_error_deg = 0.0;
  double median_translation_error_m = 0.0;
  // The same pairs' rotation angles alone, which do not depend on the fitted
  // mounting: how well the board and the rig agree at all.
  double median_angle_error_deg = 0.0;
  int pairs = 0;
  std::vector<HandEyeView> views;
};

// `view_times` per view (s, the trajectories' clock). `world_from_target`
// may be empty: the board did not move.
HandEyeSummary CalibrateHandEye(const std::vector<BoardView>& views, const std::vector<double>& view_times,
                                const CameraModel& camera, const std::vector<TimedPose3>& world_from_base,
                                const std::vector<TimedPose3>& world_from_target,
                                const HandEyeOptions& options);

}  // namespace twintag::calib
