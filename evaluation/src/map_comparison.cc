#include "twintag/evaluation/map_comparison.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "twintag/common/atomic_output.h"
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
        (in_obstacle ? c.free_inside_obstacles_in_truth : c.free_beyond_walls_in_truth).push_back(point);
        continue;
      }
      if (!map.IsOccupied(col, row)) continue;
      ++c.map_occupied;
      const Eigen::Vector2d point = truth_from_map * map.CenterOf(col, row);
      if (OccupiedNear(truth, point, options.tolerance_m)) {
        ++c.map_near_truth;
      } else {
        c.false_occupied_in_truth.push_back(point);
      }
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
      if (OccupiedNear(map, map_from_truth * truth.CenterOf(col, row), options.tolerance_m)) {
        ++c.truth_in_map;
      } else {
        c.missed_walls_in_truth.push_back(truth.CenterOf(col, row));
      }
    }
  }
  c.precision = c.map_occupied ? static_cast<double>(c.map_near_truth) / c.map_occupied : 0.0;
  c.recall = c.truth_observed ? static_cast<double>(c.truth_in_map) / c.truth_observed : 0.0;
  return c;
}

void WriteMapComparisonImage(const std::string& path, const mapping::OccupancyGrid& map,
                             const mapping::OccupancyGrid& truth, const Pose2& truth_from_map,
                             const MapComparison& comparison) {
  const int scale = std::max(1, std::min(4, 2400 / std::max(truth.width(), truth.height())));
  cv::Mat image(truth.height() * scale, truth.width() * scale, CV_8UC3, cv::Scalar(235, 235, 235));
  const auto to_pixel = [&](const Eigen::Vector2d& point_in_truth) {
    const Eigen::Vector2d local = truth.origin().inverse() * point_in_truth;
    return cv::Point(static_cast<int>(local.x() / truth.resolution() * scale),
                     static_cast<int>((truth.height() - local.y() / truth.resolution()) * scale));
  };
  const auto fill = [&](const Eigen::Vector2d& point_in_truth, const cv::Scalar& colour, int half) {
    const cv::Point p = to_pixel(point_in_truth);
    cv::rectangle(image, cv::Point(p.x - half, p.y - half), cv::Point(p.x + half, p.y + half), colour,
                  cv::FILLED);
  };
  for (int row = 0; row < truth.height(); ++row) {
    for (int col = 0; col < truth.width(); ++col) {
      if (truth.IsOccupied(col, row)) fill(truth.CenterOf(col, row), cv::Scalar(170, 170, 170), scale / 2);
    }
  }
  for (int row = 0; row < map.height(); ++row) {
    for (int col = 0; col < map.width(); ++col) {
      if (map.IsOccupied(col, row))
        fill(truth_from_map * map.CenterOf(col, row), cv::Scalar(20, 20, 20), scale / 2);
    }
  }
  // Errors on top, larger than a cell (BGR).
  const int half = std::max(2, scale);
  for (const auto& p : comparison.missed_walls_in_truth) fill(p, cv::Scalar(220, 110, 20), half);
  for (const auto& p : comparison.false_occupied_in_truth) fill(p, cv::Scalar(30, 30, 220), half);
  for (const auto& p : comparison.free_beyond_walls_in_truth) fill(p, cv::Scalar(0, 140, 255), half);
  for (const auto& p : comparison.free_inside_obstacles_in_truth) fill(p, cv::Scalar(200, 0, 200), half);
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw JobError("cannot encode " + path);
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace twintag::evaluation
