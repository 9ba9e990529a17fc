#pragma once
// Test images of a Kalibr aprilgrid: every camera pixel integrates the board
// over 4 x 4 sub-pixels (through the camera's distortion), then blur and
// seeded noise. The truth is where the camera projects each grid corner.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "twintag/calib/aprilgrid.h"
#include "twintag/common/camera_model.h"
#include "twintag/tagdb/gray_image.h"

namespace twintag::testing {

struct GridRenderOptions {
  double black_dn = 35.0, white_dn = 225.0;
  double blur_sigma_px = 0.6;
  double noise_dn = 1.0;
  unsigned seed = 1;
};

tagdb::GrayImage RenderGrid(const calib::AprilGrid& grid, const CameraModel& camera,
                            const Eigen::Isometry3d& camera_from_grid, const GridRenderOptions& options);

// camera_from_grid looking at the grid's centre from `distance_m`, the
// board turned by roll/pitch/yaw (rad) about its centre.
Eigen::Isometry3d LookAtGrid(const calib::AprilGrid& grid, double distance_m, double roll, double pitch,
                             double yaw, const Eigen::Vector2d& offset_m = Eigen::Vector2d::Zero());

CameraModel TestCamera();

// A pose from x, y, z (m) and roll, pitch, yaw (rad; applied z-y-x): a rig's
// or a board's in the rendered hand-eye and survey tests.
Eigen::Isometry3d RigPose(double x, double y, double z, double roll, double pitch,
                          double yaw);  // 640 x 480, fx 600, fy 602, a mild plumb_bob distortion.

}  // namespace twintag::testing
