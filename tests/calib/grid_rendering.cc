#include "calib/grid_rendering.h"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "twintag/tagdb/tag_family.h"

namespace twintag::testing {

namespace {

constexpr int kSubPixels = 4;

// 0 black, 1 white at a board point (grid frame, metres).
class BoardPattern {
 public:
  explicit BoardPattern(const calib::AprilGrid& grid)
      : grid_(grid), family_(tagdb::TagFamily::Create(grid.family)) {
    for (int id = 0; id < grid.num_tags(); ++id) bitmaps_.push_back(family_->Bitmap(id));
  }
  bool White(double x, double y) const {
    const double size = grid_.tag_size_m, gap = grid_.spacing_ratio * size, pitch = size + gap;
    const int col = static_cast<int>(std::floor(x / pitch)), row = static_cast<int>(std::floor(y / pitch));
    const double u = x - col * pitch, v = y - row * pitch;
    // Corner squares sit in the gaps' crossings, [i*pitch - gap, i*pitch].
    if (u >= size && v >= size && col >= -1 && col < grid_.cols && row >= -1 && row < grid_.rows)
      return false;
    if (col < 0 || row < 0 || col >= grid_.cols || row >= grid_.rows || u >= size || v >= size) return true;
    const int w = family_->width_at_border(), total = family_->total_width(), offset = (total - w) / 2;
    const double cell = size / w;
    const int cx = static_cast<int>(u / cell),
              cy = w - 1 - static_cast<int>(v / cell);  // Bitmap row 0 on top.
    return bitmaps_[row * grid_.cols + col][static_cast<size_t>(cy + offset) * total + cx + offset] > 127;
  }

 private:
  calib::AprilGrid grid_;
  std::unique_ptr<tagdb::TagFamily> family_;
  std::vector<std::vector<uint8_t>> bitmaps_;
};

}  // namespace

tagdb::GrayImage RenderGrid(const calib::AprilGrid& grid, const CameraModel& camera,
                            const Eigen::Isometry3d& camera_from_grid, const GridRenderOptions& options) {
  const BoardPattern pattern(grid);
  const Eigen::Isometry3d grid_from_camera = camera_from_grid.inverse();
  const Eigen::Vector3d origin = grid_from_camera.translation();
  cv::Mat image(camera.height, camera.width, CV_64FC1);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      double sum = 0.0;
      for (int j = 0; j < kSubPixels; ++j) {
        for (int i = 0; i < kSubPixels; ++i) {
          const Eigen::Vector2d px(u - 0.5 + (i + 0.5) / kSubPixels, v - 0.5 + (j + 0.5) / kSubPixels);
          const auto ray = camera.Unproject(px);
          double value = options.white_dn * 0.6;  // Background: a grey floor.
          if (ray) {
            const Eigen::Vector3d dir = grid_from_camera.linear() * *ray;
            if (std::abs(dir.z()) > 1e-12) {
              const double t = -origin.z() / dir.z();
              if (t > 0.0) {
                const Eigen::Vector3d p = origin + t * dir;
                const double size = grid.tag_size_m, pitch = size * (1.0 + grid.spacing_ratio);
                const bool on_board = p.x() > -pitch && p.y() > -pitch &&
                                      p.x() < grid.cols * pitch + size * 0.7 &&
                                      p.y() < grid.rows * pitch + size * 0.7;
                if (on_board) value = pattern.White(p.x(), p.y()) ? options.white_dn : options.black_dn;
              }
            }
          }
          sum += value;
        }
      }
      image.at<double>(v, u) = sum / (kSubPixels * kSubPixels);
    }
  }
  if (options.blur_sigma_px > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), options.blur_sigma_px);
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise_dn);
  tagdb::GrayImage out;
  out.width = camera.width;
  out.height = camera.height;
  out.pixels.resize(static_cast<size_t>(out.width) * out.height);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const double value = image.at<double>(v, u) + (options.noise_dn > 0.0 ? noise(rng) : 0.0);
      out.pixels[static_cast<size_t>(v) * out.width + u] =
          static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
  return out;
}

Eigen::Isometry3d LookAtGrid(const calib::AprilGrid& grid, double distance_m, double roll, double pitch,
                             double yaw, const Eigen::Vector2d& offset_m) {
  const double extent_x =
      grid.cols * grid.tag_size_m * (1.0 + grid.spacing_ratio) - grid.spacing_ratio * grid.tag_size_m;
  const double extent_y =
      grid.rows * grid.tag_size_m * (1.0 + grid.spacing_ratio) - grid.spacing_ratio * grid.tag_size_m;
  Eigen::Isometry3d centre_from_grid = Eigen::Isometry3d::Identity();
  centre_from_grid.translation() = -Eigen::Vector3d(0.5 * extent_x, 0.5 * extent_y, 0.0);
  // The camera looks down the board's -z (its optical z into the board).
  Eigen::Isometry3d camera_from_centre = Eigen::Isometry3d::Identity();
  camera_from_centre.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  camera_from_centre.translation() = Eigen::Vector3d(offset_m.x(), offset_m.y(), distance_m);
  return camera_from_centre * centre_from_grid;
}

CameraModel TestCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = 600.0;
  camera.fy = 602.0;
  camera.cx = 322.0;
  camera.cy = 238.5;
  camera.distortion = {-0.08, 0.05, 0.0005, -0.0004, 0.0};
  return camera;
}

Eigen::Isometry3d RigPose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace twintag::testing
