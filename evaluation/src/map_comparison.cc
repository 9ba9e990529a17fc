#include "twintag/evaluation/map_comparison.h"

#include <cmath>
#include <utility>
#include <vector>

#include "twintag/common/errors.h"

namespace twintag::evaluation {

namespace {

// Whether a cell of `grid` for which is(col, row) holds lies within
// `radius_m` of `point`.
template <typename Predicate>
bool CellNear(const mapping::OccupancyGrid& grid, const Eigen::Vector2d& point, double radius_m,
              Predicate is) {
  const Eigen::Vector2i center = grid.CellOf(point);
  const int r = static_cast<int>(std::ceil(radius_m / grid.resolution()));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int col = center.x() + dx, row = center.y() + dy;
      if (!grid.InBounds(col, row) || !is(grid, col, row)) continue;
      if ((grid.CenterOf(col, row) - point).norm() <= radius_m + 0.5 * grid.resolution()) return true;
    }
  }
  return false;
}

bool OccupiedNear(const mapping::OccupancyGrid& grid, const Eigen::Vector2d& point, double radius_m) {
  return CellNear(grid, point, radius_m,
                  [](const mapping::OccupancyGrid& g, int col, int row) { return g.IsOccupied(col, row); });
}

// The reference's free cells and the wall cells bordering them: a surface on
// a cell edge marks the cells on both sides, so the free cells alone stop a
// cell short of it.
std::vector<char> FreeSpaceOrItsBorder(const mapping::OccupancyGrid& truth) {
  std::vector<char> mask(static_cast<size_t>(truth.width()) * truth.height(), 0);
  for (int row = 0; row < truth.height(); ++row) {
    for (int col = 0; col < truth.width(); ++col) {
      bool touches = truth.IsFree(col, row);
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        touches = touches || (truth.InBounds(col + dx, row + dy) && truth.IsFree(col + dx, row + dy));
      }
      mask[static_cast<size_t>(row) * truth.width() + col] = touches;
    }
  }
  return mask;
}

}  // namespace

std::string MapComparisonOptions::Check() const {
  if (!(tolerance_m > 0.0) || tolerance_m > 5.0) return "tolerance must be in (0, 5] m";
  return "";
}

MapComparison CompareMaps(const mapping::OccupancyGrid& map, const mapping::OccupancyGrid& truth,
                          const Pose2& truth_from_map, const LaserSpec& laser, const std::vector<Scan>& scans,
                          const std::vector<TimedPose2>& ground_truth, const MapComparisonOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty())
    throw InputError({"", 0, "tolerance"}, problem);
  MapComparison c;
  const Pose2 map_from_truth = truth_from_map.inverse();
  const std::vector<char> free_space = FreeSpaceOrItsBorder(truth);
  const auto near_free_space = [&](const mapping::OccupancyGrid& g, int col, int row) {
    return free_space[static_cast<size_t>(row) * g.width() + col] != 0;
  };
  for (int row = 0; row < map.height(); ++row) {
    for (int col = 0; col < map.width(); ++col) {
      if (map.IsFree(col, row)) {
        // Free space the planner may drive into: it must lie in the
        // reference's free space (reachable from the robot's path).
        ++c.map_free;
        const Eigen::Vector2d point = truth_from_map * map.CenterOf(col, row);
        if (CellNear(truth, point, options.tolerance_m, near_free_space)) continue;
        const Eigen::Vector2i cell = truth.CellOf(point);
        const bool in_obstacle = truth.InBounds(cell.x(), cell.y()) && truth.IsOccupied(cell.x(), cell.y());
        ++(in_obstacle ? c.free_inside_obstacles : c.free_beyond_walls);
        continue;
      }
      if (!map.IsOccupied(col, row)) continue;
      ++c.map_occupied;
      c.map_near_truth += OccupiedNear(truth, truth_from_map * map.CenterOf(col, row), options.tolerance_m);
    }
  }
  // The reference walls the recording saw.
  std::vector<char> observed(static_cast<size_t>(truth.width()) * truth.height(), 0);
  for (const Scan& scan : scans) {
    const std::optional<Pose2> truth_from_base = InterpolatePose(ground_truth, scan.t);
    if (!truth_from_base) continue;
    const Pose2 truth_from_laser = *truth_from_base * laser.base_from_laser;
    for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (!std::isfinite(r) || r < laser.range_min_m || r >= laser.range_max_m) continue;
      const double bearing = laser.BearingOf(static_cast<int>(i));
      const Eigen::Vector2d point =
          truth_from_laser * Eigen::Vector2d(r * std::cos(bearing), r * std::sin(bearing));
      const Eigen::Vector2i cell = truth.CellOf(point);
      // A hit lands on the wall's surface: its own cell, or the nearest
      // occupied neighbour when rasterisation put the surface one cell over.
      int best = -1;
      double best_d = 1e9;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int col = cell.x() + dx, row = cell.y() + dy;
          if (!truth.InBounds(col, row) || !truth.IsOccupied(col, row)) continue;
          const double d = (truth.CenterOf(col, row) - point).norm();
          if (d < best_d) {
            best_d = d;
            best = row * truth.width() + col;
          }
        }
      }
      if (best >= 0) observed[static_cast<size_t>(best)] = 1;
    }
  }
  for (int row = 0; row < truth.height(); ++row) {
    for (int col = 0; col < truth.width(); ++col) {
      if (!observed[static_cast<size_t>(row) * truth.width() + col]) continue;
      ++c.truth_observed;
      c.truth_in_map += OccupiedNear(map, map_from_truth * truth.CenterOf(col, row), options.tolerance_m);
    }
  }
  c.precision = c.map_occupied ? static_cast<double>(c.map_near_truth) / c.map_occupied : 0.0;
  c.recall = c.truth_observed ? static_cast<double>(c.truth_in_map) / c.truth_observed : 0.0;
  return c;
}

}  // namespace twintag::evaluation
