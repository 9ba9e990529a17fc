#pragma once
// A 2D occupancy grid in the map frame. Row 0 is the bottom row (lowest y),
// as in nav2's OccupancyGrid message; the PGM file stores it flipped.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "twintag/common/pose2.h"

namespace twintag::mapping {

enum CellValue : int8_t { kUnknown = -1, kFree = 0, kOccupied = 100 };

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // All cells unknown. origin = pose of the lower-left corner of cell (0, 0).
  OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  const Pose2& origin() const { return origin_; }

  bool InBounds(int col, int row) const { return col >= 0 && row >= 0 && col < width_ && row < height_; }
  int8_t at(int col, int row) const { return cells_[static_cast<size_t>(row) * width_ + col]; }
  void set(int col, int row, int8_t value) { cells_[static_cast<size_t>(row) * width_ + col] = value; }
  bool IsOccupied(int col, int row) const { return at(col, row) > 50; }
  bool IsFree(int col, int row) const { return at(col, row) >= 0 && at(col, row) <= 50; }

  // Cell holding a map-frame point (may be out of bounds).
  Eigen::Vector2i CellOf(const Eigen::Vector2d& point_in_map) const;
  Eigen::Vector2d CenterOf(int col, int row) const;

  const std::vector<int8_t>& cells() const { return cells_; }
  std::vector<int8_t>& mutable_cells() { return cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  Pose2 origin_;
  std::vector<int8_t> cells_;
};

}  // namespace twintag::mapping
