#pragma once
// The exported map's occupancy from the optimised trajectory and its scans,
// with a free-space policy a planner can trust:
//  - a cell with min_hits returns is occupied, whatever rays crossed it later
//    (grazing beams along a wall do not dot it); a cell with fewer returns is
//    unknown, never free: a miss never overrides evidence of a hit;
//  - a return's ray clears space only up to the first wall it crosses (a
//    cell with min_hits returns, hit at least as often as crossed): a ray
//    that ends beyond a wall went through it, from a pose a little off at a
//    grazing angle, and must not open the space behind it;
//  - a no-return beam marks no obstacle, and clears space only up to the
//    first cell any return landed in (all returns are integrated before any
//    no-return ray, so a wall seen from anywhere on the run stops it), and
//    only as far as its filtered length (scan_preprocessing.h);
//  - no-return rays walk 4-connected, so none slips between diagonal wall
//    cells (a return's ray walks Bresenham's line: it ends at its hit).
// Memory grows with the area mapped: two counters per cell.

#include <string>
#include <vector>

#include "twintag/common/trajectory.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {

struct OccupancyIntegrationOptions {
  double resolution_m = 0.05;
  double insert_min_distance_m = 0.1;  // Motion filter: scans closer than this to the last one inserted...
  double insert_min_angle_rad = 0.1;   // ...and turned less than this are skipped.
  // Returns a cell needs to be occupied. One stray return (range noise one
  // cell behind a wall) would thicken walls by a cell and bias a scan fit on
  // the map: the demo's first fix 11 mm with 1, 1 mm with 2.
  int min_hits = 2;

  std::string Check() const;  // Empty if valid.
};

struct OccupancyIntegrationSummary {
  int scans_inserted = 0;
  long returns = 0;
  long return_rays_through_walls = 0;  // ...whose ray crossed a wall more than 2 cells before its end.
  long no_return_rays = 0;
  long no_return_rays_stopped = 0;  // ...that met an occupied cell before their end.
  long occupied_cells = 0, free_cells = 0;
};

// `map_from_base[i]` is the pose of `scans[i]` (same length); the grid spans
// every cell a ray reached.
OccupancyGrid IntegrateScans(const std::vector<TimedPose2>& map_from_base,
                             const std::vector<FilteredScan>& scans, const Pose2& base_from_laser,
                             const OccupancyIntegrationOptions& options,
                             OccupancyIntegrationSummary* summary = nullptr);

}  // namespace twintag::mapping
