#pragma once
// Pinhole camera with OpenCV/ROS plumb_bob distortion (k1, k2, p1, p2, k3).
// Pixel convention: integer coordinates are pixel centres (OpenCV).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "twintag/common/errors.h"

namespace twintag {

struct CameraModel {
  std::string name = "camera";
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  // plumb_bob order, as in camera.yaml: k1, k2, p1, p2, k3.
  std::array<double, 5> distortion{0.0, 0.0, 0.0, 0.0, 0.0};

  // Normalised image-plane point (x/z, y/z) to distorted normalised point.
  Eigen::Vector2d Distort(const Eigen::Vector2d& undistorted) const;
  // Inverse of Distort by Newton iterations; nullopt if it does not converge
  // (far outside the calibrated field of view).
  std::optional<Eigen::Vector2d> Undistort(const Eigen::Vector2d& distorted) const;

  // point_in_camera (optical frame) to pixel; nullopt behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_camera) const;
  // Pixel to a unit-depth ray (z = 1) in the optical frame.
  std::optional<Eigen::Vector3d> Unproject(const Eigen::Vector2d& pixel) const;

  bool Contains(const Eigen::Vector2d& pixel, double margin_px = 0.0) const;
  // Empty string if valid, else the reason.
  std::string Validate() const;
};

// Distorted image pixels <-> undistorted ("ideal") pixels of the same
// camera matrix, where straight lines stay straight and a plane maps by a
// homography. A camera with fx = 0 (none given) leaves pixels as they are.
class IdealPixels {
 public:
  explicit IdealPixels(const CameraModel& camera);
  std::optional<Eigen::Vector2d> FromImage(const Eigen::Vector2d& pixel) const;  // nullopt: no convergence.
  Eigen::Vector2d ToImage(const Eigen::Vector2d& ideal) const;

 private:
  const CameraModel& camera_;
  bool active_;
};

// The ROS camera_calibration YAML (image_width, image_height, camera_name,
// camera_matrix, distortion_model: plumb_bob, distortion_coefficients, and
// optionally rectification_matrix / projection_matrix). Throws InputError.
CameraModel ReadCameraYaml(const std::string& path);
void WriteCameraYaml(const std::string& path, const CameraModel& camera);

// Builds a camera from a diagonal field of view, centred principal point.
CameraModel CameraFromDiagonalFov(int width, int height, double diagonal_fov_rad);

}  // namespace twintag
