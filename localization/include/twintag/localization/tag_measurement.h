#pragma once
// Detections to tag observations in base_link: IPPE per detection through the
// camera model, then base_from_camera; positions carry the measurement
// model's covariance.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/dataset.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {

// Pixel noise against the tag's apparent side L and the motion blur's smear
// length b (px): hypot(base_px, at_32px * 32 / L, smear_gain * b * b / L):
// flat for large sharp tags, growing as they shrink, and with the smear in
// proportion to the fraction of the tag it covers (b / L) times its length
// (bench/tag-model: the size error of template-fitted tags is 0.018 px at
// b / L < 0.05 and 0.066 px at 0.15-0.3, near-Gaussian within each band).
struct PixelNoise {
  double base_px = 0.0;
  double at_32px = 0.0;
  double smear_gain = 0.0;
  double At(double side_px, double smear_px) const;
};

// What one corner method leaves in the pose IPPE solves from its corners:
// the tag centre across the ray (per axis) and the apparent size, whose
// relative error is the depth's.
struct CornerMethodNoise {
  PixelNoise centre;
  PixelNoise size;
};

// How good a tag position measured by the camera is. At distance d, apparent
// side L and smear b: sigma_lateral = d centre(L, b) / f across the ray and
// sigma_depth = d size(L, b) / L along it, each for the detection's corner
// method; b = f |yaw rate| exposure_s (a turning robot smears the image, and
// the odometry says how fast it turns). Calibrated on the simulator's rendered tag pairs at 1-9 m and 0-55
// deg (bench/tag-model: `tag_model_study` prints the fit these defaults come
// from; tests/localization/measurement_model_test checks them on views it
// did not see). The floor stands for what a perfect renderer lacks: camera
// calibration and mounting errors.
struct TagMeasurementModel {
  CornerMethodNoise edges = {{0.0005, 0.0187, 0.0650}, {0.0075, 0.0261, 0.0811}};
  CornerMethodNoise template_fit = {{0.0097, 0.0049, 0.0269}, {0.0120, 0.0085, 0.0823}};
  CornerMethodNoise library = {{0.06, 0.0, 0.0}, {0.11, 0.0, 0.0}};
  double exposure_s = 0.015;  // The simulator's C920; for the smear length.
  double noise_scale = 1.0;   // Every pixel noise above times this (a worse camera, a worse calibration).
  double min_position_sigma_m = 0.00002;
  // Single-tag baseline only: the tag's rotation from its corners, about
  // 2 sigma / (f s / d); not calibrated (the dual and multi fixes never use it).
  double rotation_corner_sigma_px = 0.3;

  const CornerMethodNoise& For(tagdb::CornerMethod method) const;
  double SmearPx(double focal_px, double yaw_rate_radps) const;
  Eigen::Matrix3d PositionCovarianceInCamera(const Eigen::Vector3d& tag_in_camera, double focal_px,
                                             double side_px, double smear_px,
                                             tagdb::CornerMethod method) const;
  double RotationSigma(double distance_m, double focal_px, double size_m) const;
  std::string Check() const;  // Empty if valid, else the reason.
};

// Square root of the quadrilateral's area, in pixels.
double TagSidePx(const std::array<Eigen::Vector2d, 4>& corners_px);

// Tags the database does not know are measured at `default_size_m` (their
// ids reach the fix, which reports them); a detection IPPE cannot solve is
// dropped. `yaw_rate_radps`: the robot's turn rate while the image was
// exposed (YawRateAt), 0 when unknown.
std::vector<TagObservation> MeasureTags(const std::vector<tagdb::TagDetection>& detections,
                                        const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                                        const tagdb::TagDatabase& database, double default_size_m,
                                        const TagMeasurementModel& model, double yaw_rate_radps);

// The odometry's turn rate at t, over the samples within +-half_window_s
// (0 with fewer than two).
double YawRateAt(const std::vector<OdomSample>& odometry, double t, double half_window_s = 0.05);

}  // namespace twintag::localization
