#include "twintag/common/camera_model.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/plumb_bob.h"

namespace twintag {

Eigen::Vector2d CameraModel::Distort(const Eigen::Vector2d& p) const {
  Eigen::Vector2d out;
  PlumbBobDistort(distortion.data(), p.x(), p.y(), &out.x(), &out.y());
  return out;
}

std::optional<Eigen::Vector2d> CameraModel::Undistort(const Eigen::Vector2d& distorted) const {
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  Eigen::Vector2d p = distorted;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial_dr2 = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
    const Eigen::Vector2d residual = Distort(p) - distorted;
    if (residual.norm() < 1e-14) return p;
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
    jacobian(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    jacobian(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
    jacobian(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
    if (std::abs(jacobian.determinant()) < 1e-12) return std::nullopt;
    p -= jacobian.inverse() * residual;
    if (!p.allFinite() || p.norm() > 10.0) return std::nullopt;
  }
  if ((Distort(p) - distorted).norm() < 1e-9) return p;
  return std::nullopt;
}

IdealPixels::IdealPixels(const CameraModel& camera)
    : camera_(camera), active_(camera.fx > 0.0 && camera.fy > 0.0) {}

std::optional<Eigen::Vector2d> IdealPixels::FromImage(const Eigen::Vector2d& pixel) const {
  if (!active_) return pixel;
  const auto n =
      camera_.Undistort({(pixel.x() - camera_.cx) / camera_.fx, (pixel.y() - camera_.cy) / camera_.fy});
  if (!n) return std::nullopt;
  return Eigen::Vector2d(camera_.fx * n->x() + camera_.cx, camera_.fy * n->y() + camera_.cy);
}

Eigen::Vector2d IdealPixels::ToImage(const Eigen::Vector2d& ideal) const {
  if (!active_) return ideal;
  const Eigen::Vector2d d =
      camera_.Distort({(ideal.x() - camera_.cx) / camera_.fx, (ideal.y() - camera_.cy) / camera_.fy});
  return {camera_.fx * d.x() + camera_.cx, camera_.fy * d.y() + camera_.cy};
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& point_in_camera) const {
  if (!(point_in_camera.z() > 1e-9)) return std::nullopt;
  const Eigen::Vector2d normalized = point_in_camera.head<2>() / point_in_camera.z();
  const Eigen::Vector2d d = Distort(normalized);
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

std::optional<Eigen::Vector3d> CameraModel::Unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d distorted((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  const auto undistorted = Undistort(distorted);
  if (!undistorted) return std::nullopt;
  return Eigen::Vector3d(undistorted->x(), undistorted->y(), 1.0);
}

bool CameraModel::Contains(const Eigen::Vector2d& pixel, double margin_px) const {
  return pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px &&
         pixel.x() <= width - 0.5 - margin_px && pixel.y() <= height - 0.5 - margin_px;
}

std::string CameraModel::Validate() const {
  if (width <= 0 || height <= 0) return "image size must be positive";
  if (!(fx > 0.0) || !(fy > 0.0)) return "focal lengths must be positive";
  if (!std::isfinite(cx) || !std::isfinite(cy)) return "principal point must be finite";
  for (double d : distortion) {
    if (!std::isfinite(d)) return "distortion coefficients must be finite";
  }
  return "";
}

namespace {

std::vector<double> ReadMatrix(const ConfigNode& root, const std::string& key, int rows, int cols) {
  const ConfigNode m = root.Child(key);
  const int got_rows = m.GetInt("rows");
  const int got_cols = m.GetInt("cols");
  if (got_rows != rows || got_cols != cols) {
    m.Fail("rows", "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " +
                       std::to_string(got_rows) + "x" + std::to_string(got_cols));
  }
  std::vector<double> data = m.GetDoubles("data", static_cast<size_t>(rows) * static_cast<size_t>(cols));
  m.CheckAllKeysUsed();
  return data;
}

}  // namespace

CameraModel ReadCameraYaml(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  CameraModel camera;
  camera.width = root.GetInt("image_width");
  camera.height = root.GetInt("image_height");
  if (camera.width <= 0) root.Fail("image_width", "must be positive");
  if (camera.height <= 0) root.Fail("image_height", "must be positive");
  camera.name = root.GetString("camera_name", "camera");
  const std::vector<double> k = ReadMatrix(root, "camera_matrix", 3, 3);
  if (!(k[0] > 0.0) || !(k[4] > 0.0)) root.Fail("camera_matrix", "focal lengths must be positive");
  if (k[1] != 0.0) root.Fail("camera_matrix", "skew is not supported (entry 0,1 must be 0)");
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    root.Fail("camera_matrix", "last row must be [0, 0, 1] and entry 1,0 must be 0");
  }
  camera.fx = k[0];
  camera.cx = k[2];
  camera.fy = k[4];
  camera.cy = k[5];
  const std::string model = root.GetString("distortion_model");
  if (model != "plumb_bob") root.Fail("distortion_model", "only plumb_bob is supported, got '" + model + "'");
  const std::vector<double> d = ReadMatrix(root, "distortion_coefficients", 1, 5);
  for (int i = 0; i < 5; ++i) camera.distortion[i] = d[i];
  if (root.Has("rectification_matrix")) ReadMatrix(root, "rectification_matrix", 3, 3);
  if (root.Has("projection_matrix")) ReadMatrix(root, "projection_matrix", 3, 4);
  root.CheckAllKeysUsed();
  return camera;
}

void WriteCameraYaml(const std::string& path, const CameraModel& c) {
  std::ostringstream out;
  out.precision(12);
  out << "image_width: " << c.width << "\n"
      << "image_height: " << c.height << "\n"
      << "camera_name: " << c.name << "\n"
      << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, " << c.fy
      << ", " << c.cy << ", 0, 0, 1]\n"
      << "distortion_model: plumb_bob\n"
      << "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [" << c.distortion[0] << ", "
      << c.distortion[1] << ", " << c.distortion[2] << ", " << c.distortion[3] << ", " << c.distortion[4]
      << "]\n"
      << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, 0, "
      << c.fy << ", " << c.cy << ", 0, 0, 0, 1, 0]\n";
  WriteStringAtomically(path, out.str());
}

CameraModel CameraFromDiagonalFov(int width, int height, double diagonal_fov_rad) {
  CameraModel camera;
  camera.width = width;
  camera.height = height;
  const double half_diagonal_px = 0.5 * std::hypot(width, height);
  camera.fx = camera.fy = half_diagonal_px / std::tan(0.5 * diagonal_fov_rad);
  camera.cx = 0.5 * (width - 1);
  camera.cy = 0.5 * (height - 1);
  return camera;
}

}  // namespace twintag
