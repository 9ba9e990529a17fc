#pragma once
// Turns raw ranges into the points the SLAM front end matches: range limits,
// inf/nan handling, and voxel downsampling (PCL's VoxelGrid).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"

namespace twintag::mapping {

struct ScanFilterOptions {
  double min_range_m = 0.15;    // Closer returns are the robot itself or noise.
  double max_range_m = 30.0;    // Farther returns are kept as free-space rays only.
  double voxel_size_m = 0.025;  // Downsampling cell; 0 disables.
  // No-return beams clear space only this far: beyond it the world is unseen
  // (open doors, windows), not known to be empty.
  // A no-return ray clears no cell the map holds occupied, and marks no
  // obstacle at its end.
  double missing_data_ray_length_m = 5.0;
  // A run of at most this many no-return beams with returns on both sides is
  // a dark spot on a surface, not open space: its rays stop dropout_margin
  // short of the nearer neighbour's range. 0 treats every dropout as open.
  int dropout_max_run_beams = 3;
  double dropout_margin_m = 0.10;

  std::string Check() const;  // Empty if valid.
};

struct FilteredScan {
  double t = 0.0;
  std::vector<Eigen::Vector2f> hits_in_base;    // Returns within range, downsampled.
  std::vector<Eigen::Vector2f> misses_in_base;  // Where no-return rays stop clearing (see the options).
  int invalid_beams = 0;                        // nan, or closer than min_range.
};

FilteredScan FilterScan(const Scan& scan, const LaserSpec& laser, const ScanFilterOptions& options);

}  // namespace twintag::mapping
