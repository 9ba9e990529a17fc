#pragma once
// Whether a scan, placed on a submap, agrees with what the submap says about
// the space its rays crossed: the fraction of its rays that contradict it,
// passing through a wall the grid is sure of well before their return (the
// scan would have seen that wall) or returning from a cell the grid is sure
// is free. A place that fits by its outline (a room the mirror image of
// another) but not by what stands in it is contradicted.

#include <Eigen/Core>
#include <string>

#include "twintag/common/pose2.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {

struct RayContradictionOptions {
  double wall_probability = 0.65;  // A wall: a cell at least this sure...
  double wall_margin_m = 0.3;      // ...more than this before the return.
  double free_probability = 0.3;   // A known cell below this is free.

  std::string Check() const;
};

double FractionContradicted(const ProbabilityGrid& grid, const FilteredScan& scan,
                            const Eigen::Vector2f& laser_in_base, const Pose2& grid_from_base,
                            const RayContradictionOptions& options);

}  // namespace twintag::mapping
