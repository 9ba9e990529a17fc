#pragma once
// Distance to the nearest occupied cell for every cell of an occupancy grid:
// an exact Euclidean distance transform (Felzenszwalb & Huttenlocher, two
// separable O(N) passes), clamped at a maximum distance and stored in 16 bits
// per cell. The likelihood-field sensor model and the LiDAR agreement gate
// read it.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "twintag/mapping/occupancy_grid.h"

namespace twintag::localization {

class DistanceField {
 public:
  DistanceField() = default;
  // Throws std::invalid_argument for max_distance_m <= 0 or an empty grid.
  static DistanceField Build(const mapping::OccupancyGrid& grid, double max_distance_m);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  double max_distance() const { return max_distance_m_; }
  // grid_from_map: map-frame point to grid metres (origin at cell (0,0)'s corner).
  const Pose2& grid_from_map() const { return grid_from_map_; }

  // Quantized distance of a cell; 0 = occupied, kMaxCode = max_distance or more.
  static constexpr uint16_t kMaxCode = 65535;
  uint16_t code(int col, int row) const { return codes_[static_cast<size_t>(row) * width_ + col]; }
  double CodeToMetres(uint16_t c) const { return c * metres_per_code_; }
  // Distance at a map-frame point; max_distance outside the grid.
  double DistanceAt(const Eigen::Vector2d& point_in_map) const;
  // Code at grid-metre coordinates (already in grid_from_map), kMaxCode outside.
  uint16_t CodeAtGridPoint(double x_grid_m, double y_grid_m) const {
    // floor() as a truncation after an offset: exact for any point less than
    // kFloorOffset cells below the grid (the rest are outside it anyway), one
    // instruction where baseline x86-64 has no rounding one. The sensor
    // model's inner loop.
    const int col = static_cast<int>(x_grid_m * inv_resolution_ + kFloorOffset) - kFloorOffset;
    const int row = static_cast<int>(y_grid_m * inv_resolution_ + kFloorOffset) - kFloorOffset;
    if (static_cast<unsigned>(col) >= static_cast<unsigned>(width_) ||
        static_cast<unsigned>(row) >= static_cast<unsigned>(height_))
      return kMaxCode;
    return codes_[static_cast<size_t>(row) * width_ + col];
  }

  size_t MemoryBytes() const { return codes_.capacity() * sizeof(uint16_t); }

 private:
  static constexpr int kFloorOffset = 1 << 20;
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  double inv_resolution_ = 20.0;
  double max_distance_m_ = 2.0;
  double metres_per_code_ = 0.0;
  Pose2 grid_from_map_;
  std::vector<uint16_t> codes_;
};

}  // namespace twintag::localization
