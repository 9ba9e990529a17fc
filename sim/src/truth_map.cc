#include "twintag/sim/truth_map.h"

#include <cmath>
#include <deque>

#include "twintag/common/errors.h"
#include "twintag/sim/scene.h"

namespace twintag::sim {

mapping::OccupancyGrid RasterizeTruthMap(const World& world, double resolution_m,
                                         const std::vector<Eigen::Vector2d>& free_seeds_in_map) {
  const double laser_height = world.laser.spec.height_m;
  const std::vector<Segment2> segments = ObstacleSegments(world, laser_height);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = Eigen::Vector2d::Constant(-1e18);
  for (const Segment2& s : segments) {
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
  }
  for (const Eigen::Vector2d& p : free_seeds_in_map) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  constexpr double kMarginM = 1.0;
  lo -= Eigen::Vector2d::Constant(kMarginM);
  hi += Eigen::Vector2d::Constant(kMarginM);
  // Snap the origin to the resolution so maps of one world line up.
  lo = (lo / resolution_m).array().floor().matrix() * resolution_m;
  const double cells_x = std::ceil((hi.x() - lo.x()) / resolution_m);
  const double cells_y = std::ceil((hi.y() - lo.y()) / resolution_m);
  constexpr double kMaxCells = 2e8;  // 200 MB of int8.
  if (!(cells_x * cells_y <= kMaxCells)) {
    throw InputError({world.source_file, 0, ""}, "the world spans " + std::to_string(hi.x() - lo.x()) +
                                                     " x " + std::to_string(hi.y() - lo.y()) +
                                                     " m: too large for a truth map at this resolution");
  }
  const int width = static_cast<int>(cells_x);
  const int height = static_cast<int>(cells_y);
  mapping::OccupancyGrid grid(width, height, resolution_m, Pose2(lo.x(), lo.y(), 0.0));

  // Boundaries: dense samples along every segment mark each cell it crosses.
  // A surface lying exactly on a cell edge belongs to both cells: marking
  // only one (the floor) would shift every such wall by half a cell toward
  // +x/+y, and a localizer scoring against this map would inherit the bias.
  const double step = 0.2 * resolution_m;
  constexpr double kEdgeEpsilon = 1e-6;  // In cells.
  const auto mark = [&](int col, int row) {
    if (grid.InBounds(col, row)) grid.set(col, row, mapping::kOccupied);
  };
  for (const Segment2& s : segments) {
    const double length = (s.b - s.a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = s.a + (s.b - s.a) * (static_cast<double>(k) / n);
      const Eigen::Vector2d g = (p - lo) / resolution_m;
      // Cells on both sides of an edge the point sits on (within epsilon).
      const int col_lo = static_cast<int>(std::floor(g.x() - kEdgeEpsilon));
      const int col_hi = static_cast<int>(std::floor(g.x() + kEdgeEpsilon));
      const int row_lo = static_cast<int>(std::floor(g.y() - kEdgeEpsilon));
      const int row_hi = static_cast<int>(std::floor(g.y() + kEdgeEpsilon));
      for (int col = col_lo; col <= col_hi; ++col) {
        for (int row = row_lo; row <= row_hi; ++row) mark(col, row);
      }
    }
  }
  // Solid interiors.
  for (const auto& outline : ObstacleFootprints(world, laser_height)) {
    Eigen::Vector2d olo = outline[0], ohi = outline[0];
    for (const auto& p : outline) {
      olo = olo.cwiseMin(p);
      ohi = ohi.cwiseMax(p);
    }
    const Eigen::Vector2i c0 = grid.CellOf(olo), c1 = grid.CellOf(ohi);
    for (int row = std::max(0, c0.y()); row <= std::min(height - 1, c1.y()); ++row) {
      for (int col = std::max(0, c0.x()); col <= std::min(width - 1, c1.x()); ++col) {
        const Eigen::Vector2d center = grid.CenterOf(col, row);
        if (PointInPolygon(outline, center.x(), center.y())) grid.set(col, row, mapping::kOccupied);
      }
    }
  }
  // Free space: flood fill from the seeds through non-occupied cells.
  std::deque<Eigen::Vector2i> queue;
  for (const Eigen::Vector2d& seed : free_seeds_in_map) {
    const Eigen::Vector2i cell = grid.CellOf(seed);
    if (grid.InBounds(cell.x(), cell.y()) && grid.at(cell.x(), cell.y()) == mapping::kUnknown) {
      grid.set(cell.x(), cell.y(), mapping::kFree);
      queue.push_back(cell);
    }
  }
  while (!queue.empty()) {
    const Eigen::Vector2i c = queue.front();
    queue.pop_front();
    const Eigen::Vector2i neighbours[4] = {
        {c.x() + 1, c.y()}, {c.x() - 1, c.y()}, {c.x(), c.y() + 1}, {c.x(), c.y() - 1}};
    for (const Eigen::Vector2i& nb : neighbours) {
      if (grid.InBounds(nb.x(), nb.y()) && grid.at(nb.x(), nb.y()) == mapping::kUnknown) {
        grid.set(nb.x(), nb.y(), mapping::kFree);
        queue.push_back(nb);
      }
    }
  }
  return grid;
}

}  // namespace twintag::sim
