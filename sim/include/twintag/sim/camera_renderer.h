#pragma once
// Renders gray camera images of the scene: exact per-pixel ray casting through
// the plumb_bob model (so distortion bends straight edges as a real lens
// does), supersampled AprilTag plates, then exposure, motion and optical blur,
// vignetting and sensor noise.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "twintag/sim/scene.h"
#include "twintag/sim/world.h"

namespace twintag::sim {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // Row-major, row 0 at the top.
};

// Per-image photometric effects, drawn by the simulator.
struct ImageEffects {
  double gain = 1.0;            // Exposure multiplier.
  double blur_sigma_px = 0.0;   // Gaussian optical blur.
  double motion_blur_px = 0.0;  // Horizontal smear length (signed).
  bool sensor_noise = true;
};

struct TagProjection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners_px;  // Detector order (see tag_family.h).
  double distance_m = 0.0;                    // Camera to tag centre.
  bool visible = false;                       // All corners in the image, unoccluded, facing the camera.
};

class CameraRenderer {
 public:
  CameraRenderer(const Scene& scene, const CameraSim& camera);

  // With `projections`, also the true tag corners seen in this image.
  GrayImage Render(const Eigen::Isometry3d& map_from_camera, const ImageEffects& effects,
                   std::mt19937_64& rng, std::vector<TagProjection>* projections = nullptr) const;
  // True tag corner pixels, with visibility from the scene's depth.
  std::vector<TagProjection> ProjectTags(const Eigen::Isometry3d& map_from_camera) const;

  // Draws the effects of one image taken while the robot moves at yaw_rate.
  ImageEffects DrawEffects(double yaw_rate_radps, std::mt19937_64& rng) const;

 private:
  struct Buffers;
  void RasterizeSurfaces(const Eigen::Isometry3d& camera_from_map, Buffers* buffers) const;
  void ShadeSurfaces(Buffers* buffers) const;
  void CompositeTags(const Eigen::Isometry3d& camera_from_map, Buffers* buffers) const;
  bool PixelBounds(const std::vector<Eigen::Vector3d>& polygon_in_camera, int* x0, int* y0, int* x1,
                   int* y1) const;

  const Scene& scene_;
  CameraSim camera_;
  std::vector<Eigen::Vector2f> rays_;  // Undistorted (x/z, y/z) of each pixel centre.
  double max_ray_x_ = 1.0;             // Frustum half-widths (x/z, y/z) just beyond the image.
  double max_ray_y_ = 1.0;
};

}  // namespace twintag::sim
