#pragma once
// camera_from_tag from one detection's four corners: OpenCV's IPPE for
// squares (Collins & Bartoli 2014) on undistorted, normalised corners, so the
// lens distortion of the camera model is applied exactly. A planar square
// seen small has two poses that explain it almost equally (mirrored tilt);
// both are returned, better first, for callers to resolve across views.

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "twintag/common/camera_model.h"

namespace twintag::tagdb {

struct CameraFromTagCandidate {
  Eigen::Isometry3d camera_from_tag = Eigen::Isometry3d::Identity();
  double reprojection_rms_px = 0.0;  // Through the full camera model.
};

// Corners in the detector's order (see tag_family.h). Empty when a corner
// cannot be undistorted or the solver finds nothing.
std::vector<CameraFromTagCandidate> EstimateCameraFromTag(const std::array<Eigen::Vector2d, 4>& corners_px,
                                                          const CameraModel& camera, double size_m);

}  // namespace twintag::tagdb
