#pragma once
// Camera intrinsics from aprilgrid views: OpenCV's calibrateCamera for the
// start, then a Ceres bundle adjustment of the intrinsics, the distortion and
// every view's pose over all corners, with corner and view outliers removed
// and the intrinsics' standard deviations from the solution's covariance.

#include <Eigen/Geometry>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "twintag/calib/board_views.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/enum_names.h"

namespace twintag::calib {

enum class DistortionModel { kPlumbBob, kRadTan4, kNone };  // k1 k2 p1 p2 k3 | k3 = 0 | none.
inline constexpr EnumName<DistortionModel> kDistortionModelNames[] = {
    {DistortionModel::kPlumbBob, "plumb_bob"},
    {DistortionModel::kRadTan4, "radtan4"},
    {DistortionModel::kNone, "none"},
};
inline const char* DistortionModelName(DistortionModel model) { return NameOf(kDistortionModelNames, model); }
// Throws std::invalid_argument naming the known models.
DistortionModel ParseDistortionModel(const std::string& name);

struct CameraCalibrationOptions {
  DistortionModel model = DistortionModel::kPlumbBob;
  int min_corners_per_view = 16;  // Fewer: the view is not used.
  double outlier_sigmas = 4.0;    // A corner this many robust sigmas off is left out...
  double min_outlier_px = 0.5;    // ...but never one closer than this.
  double max_view_rms_px = 1.0;   // A view worse than this after the outliers is rejected.
  int max_rounds = 4;             // Solve, remove outliers, solve again.
  // The views' corners must reach min_coverage of the cells of a
  // coverage_grid x coverage_grid division of the image: where no corner
  // fell, the distortion is extrapolated.
  int coverage_grid = 4;
  double min_coverage = 0.5;
  std::string camera_name = "camera";
  std::string Check() const;
};

enum class CalibrationStatus { kConverged, kTooFewViews, kPoorCoverage, kFailed };
inline constexpr EnumName<CalibrationStatus> kCalibrationStatusNames[] = {
    {CalibrationStatus::kConverged, "converged"},
    {CalibrationStatus::kTooFewViews, "too_few_views"},
    {CalibrationStatus::kPoorCoverage, "poor_coverage"},
    {CalibrationStatus::kFailed, "failed"},
};
inline const char* CalibrationStatusName(CalibrationStatus status) {
  return NameOf(kCalibrationStatusNames, status);
}

struct ViewResidual {
  std::string file;
  int corners = 0;      // Detected.
  int used = 0;         // After outliers.
  double rms_px = 0.0;  // Over the used corners.
  double max_px = 0.0;
  bool rejected = false;
  std::string why;  // Empty unless rejected.
  Eigen::Isometry3d camera_from_grid = Eigen::Isometry3d::Identity();
};

struct CameraCalibrationSummary {
  CalibrationStatus status = CalibrationStatus::kFailed;
  std::string message;
  CameraModel camera;
  double rms_px = 0.0;  // Over every used corner of every used view.
  int views_used = 0;
  int corners_used = 0;
  int outlier_corners = 0;
  // 1-sigma of fx, fy, cx, cy, k1, k2, p1, p2, k3 (0 for fixed ones).
  std::array<double, 9> stddev{};
  std::vector<ViewResidual> views;  // One per input view, in order.
  double coverage = 0.0;            // Of the image's cells, those a corner of a usable view fell in.
};

CameraCalibrationSummary CalibrateCamera(const std::vector<BoardView>& views,
                                         const CameraCalibrationOptions& options);

// How much fx, fy, cx, cy move when views are left out: the calibration is
// repeated without `leave_out` views for `subsets` subsets drawn by `rng`
// (plus consecutive blocks of views, the usual way a bad stretch of a
// recording drops out). Views the full calibration rejected stay out.
struct StabilitySummary {
  int subsets = 0;                        // Calibrations run (converged ones counted).
  std::array<double, 4> max_change_px{};  // fx, fy, cx, cy against the full calibration.
  std::array<double, 4> rms_change_px{};
};
StabilitySummary LeaveOutStability(const std::vector<BoardView>& views, const CameraCalibrationSummary& full,
                                   const CameraCalibrationOptions& options, int leave_out, int subsets,
                                   std::mt19937* rng);

}  // namespace twintag::calib
