#include "testing/fixtures.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace twintag::testing {

namespace {

constexpr double kResolution = 0.05;
constexpr double kMargin = 0.5;

struct Box {
  double x0, y0, x1, y1;
};

// The room's obstacles in map coordinates: outer walls with a notch, two boxes.
bool InsideSolid(double x, double y) {
  const Box solids[] = {{6.5, 4.5, 10.0, 7.0},  // The notch: an L-shaped room.
                        {3.0, 2.0, 3.6, 3.2},   // Box a (tags 1, 2 on its left face).
                        {7.5, 1.0, 8.3, 1.4}};  // Box b.
  for (const Box& b : solids) {
    if (x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1) return true;
  }
  return false;
}

}  // namespace

mapping::OccupancyGrid TinyRoom() {
  const int width = static_cast<int>(std::lround((10.0 + 2 * kMargin) / kResolution));
  const int height = static_cast<int>(std::lround((7.0 + 2 * kMargin) / kResolution));
  mapping::OccupancyGrid grid(width, height, kResolution, Pose2(-kMargin, -kMargin, 0.0));
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector2d c = grid.CenterOf(col, row);
      const bool outside = c.x() < 0.0 || c.y() < 0.0 || c.x() > 10.0 || c.y() > 7.0;
      if (outside) continue;  // Unknown.
      const bool wall = c.x() < kResolution || c.y() < kResolution || c.x() > 10.0 - kResolution ||
                        c.y() > 7.0 - kResolution;
      const bool solid = InsideSolid(c.x(), c.y());
      // Only the solids' rims are seen: their inside stays unknown, as in a real map.
      const bool rim = solid && (!InsideSolid(c.x() - kResolution, c.y()) || !InsideSolid(c.x() + kResolution, c.y()) ||
                                 !InsideSolid(c.x(), c.y() - kResolution) || !InsideSolid(c.x(), c.y() + kResolution));
      grid.set(col, row, wall || rim ? mapping::kOccupied : solid ? mapping::kUnknown : mapping::kFree);
    }
  }
  return grid;
}

LaserSpec TinyLaser() {
  LaserSpec laser;
  laser.beams = 181;
  laser.angle_min_rad = -0.75 * M_PI;
  laser.angle_increment_rad = 1.5 * M_PI / 180.0;
  laser.range_min_m = 0.05;
  laser.range_max_m = 12.0;
  laser.height_m = 0.3;
  return laser;
}

Scan SynthesizeScan(const mapping::OccupancyGrid& grid, const LaserSpec& laser, const Pose2& map_from_base,
                    double t, double noise_sigma_m, std::mt19937_64* rng) {
  Scan scan;
  scan.t = t;
  const Pose2 map_from_laser = map_from_base * laser.base_from_laser;
  std::normal_distribution<double> noise(0.0, noise_sigma_m);
  const double step = grid.resolution() / 4.0;
  for (int i = 0; i < laser.beams; ++i) {
    const double bearing = map_from_laser.yaw + laser.BearingOf(i);
    const Eigen::Vector2d direction(std::cos(bearing), std::sin(bearing));
    float range = std::numeric_limits<float>::infinity();
    for (double r = laser.range_min_m; r <= laser.range_max_m; r += step) {
      const Eigen::Vector2i cell = grid.CellOf(map_from_laser.translation() + r * direction);
      if (!grid.InBounds(cell.x(), cell.y())) break;
      if (grid.IsOccupied(cell.x(), cell.y())) {
        const double noisy = rng != nullptr && noise_sigma_m > 0.0 ? r + noise(*rng) : r;
        range = static_cast<float>(noisy);
        break;
      }
    }
    scan.ranges_m.push_back(range);
  }
  return scan;
}

tagdb::TagDatabase TinyRoomTags() {
  tagdb::TagDatabase db;
  // map_from_tag for a tag on a wall whose face looks along `facing` (yaw).
  const auto on_wall = [](int id, double x, double y, double facing) {
    tagdb::TagRecord tag;
    tag.id = id;
    tag.size_m = 0.16;
    tag.map_from_tag.translation() = Eigen::Vector3d(x, y, 0.6);
    // Tag z (out of the face) along `facing`, tag y up.
    const Eigen::Vector3d z(std::cos(facing), std::sin(facing), 0.0), y_axis = Eigen::Vector3d::UnitZ();
    tag.map_from_tag.linear().col(0) = y_axis.cross(z);
    tag.map_from_tag.linear().col(1) = y_axis;
    tag.map_from_tag.linear().col(2) = z;
    return tag;
  };
  db.tags = {on_wall(1, 3.0, 2.3, M_PI), on_wall(2, 3.0, 2.9, M_PI),       // Box a, facing -x.
             on_wall(3, 9.95, 1.9, M_PI), on_wall(4, 9.95, 2.5, M_PI),     // East wall.
             on_wall(5, 1.2, 6.95, -M_PI / 2), on_wall(6, 1.8, 6.95, -M_PI / 2)};  // North wall.
  db.pairs = {{1, 2}, {3, 4}, {5, 6}};
  return db;
}

std::vector<localization::TagObservation> SynthesizeTagView(const tagdb::TagDatabase& database,
                                                            const Pose2& map_from_base,
                                                            const TagViewOptions& options, std::mt19937_64* rng) {
  std::vector<localization::TagObservation> out;
  const Eigen::Isometry3d map_from_base3 = map_from_base.ToIsometry3();
  std::normal_distribution<double> noise(0.0, options.position_sigma_m);
  for (const tagdb::TagRecord& tag : database.tags) {
    const Eigen::Isometry3d base_from_tag = map_from_base3.inverse() * tag.map_from_tag;
    const Eigen::Vector3d ray = base_from_tag.translation() - options.camera_in_base;
    const double bearing = std::atan2(ray.y(), ray.x());
    const bool faces_camera = base_from_tag.linear().col(2).dot(ray) < 0.0;
    if (ray.norm() > options.max_distance_m || std::abs(bearing) > options.half_fov_rad || !faces_camera) continue;
    localization::TagObservation o;
    o.id = tag.id;
    o.base_from_tag = base_from_tag;
    if (rng != nullptr) {
      o.base_from_tag.translation() += Eigen::Vector3d(noise(*rng), noise(*rng), noise(*rng));
    }
    o.position_covariance = Eigen::Matrix3d::Identity() * options.position_sigma_m * options.position_sigma_m;
    o.camera_in_base = options.camera_in_base;
    o.distance_m = ray.norm();
    o.rotation_sigma_rad = 0.02;
    o.reprojection_rms_px = 0.1;
    out.push_back(o);
  }
  return out;
}

::testing::AssertionResult PoseNear(const Pose2& actual, const Pose2& expected, double tolerance_m,
                                    double tolerance_rad) {
  const double d = std::hypot(actual.x - expected.x, actual.y - expected.y);
  const double a = std::abs(NormalizeAngle(actual.yaw - expected.yaw));
  if (d <= tolerance_m && a <= tolerance_rad) return ::testing::AssertionSuccess();
  std::ostringstream why;
  why << "(" << actual.x << ", " << actual.y << ", " << actual.yaw << ") is " << d << " m and " << a
      << " rad from (" << expected.x << ", " << expected.y << ", " << expected.yaw << "); tolerance "
      << tolerance_m << " m, " << tolerance_rad << " rad";
  return ::testing::AssertionFailure() << why.str();
}

::testing::AssertionResult IsometryNear(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                                        double tolerance_m, double tolerance_rad) {
  const double d = (actual.translation() - expected.translation()).norm();
  const double a = Eigen::AngleAxisd(actual.linear().transpose() * expected.linear()).angle();
  if (d <= tolerance_m && a <= tolerance_rad) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "translation " << d << " m, rotation " << a << " rad apart; tolerance "
                                       << tolerance_m << " m, " << tolerance_rad << " rad";
}

}  // namespace twintag::testing
