#include "twintag/mapping/occupancy_grid.h"

#include <cmath>

namespace twintag::mapping {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin)
    : width_(width),
      height_(height),
      resolution_m_(resolution_m),
      origin_(origin),
      cells_(static_cast<size_t>(width) * height, kUnknown) {}

Eigen::Vector2i OccupancyGrid::CellOf(const Eigen::Vector2d& point_in_map) const {
  const Eigen::Vector2d local = origin_.inverse() * point_in_map;
  return {static_cast<int>(std::floor(local.x() / resolution_m_)),
          static_cast<int>(std::floor(local.y() / resolution_m_))};
}

Eigen::Vector2d OccupancyGrid::CenterOf(int col, int row) const {
  return origin_ * Eigen::Vector2d((col + 0.5) * resolution_m_, (row + 0.5) * resolution_m_);
}

}  // namespace twintag::mapping
