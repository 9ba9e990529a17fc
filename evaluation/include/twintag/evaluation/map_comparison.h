#pragma once
// A built map against a reference map of the same place (the simulator's
// truth/map.pgm): occupied-cell precision (map walls near a true wall) and
// recall (true walls the recording saw that are in the map), and free cells
// where no robot can be (inside an obstacle, beyond the outer walls), at a
// distance tolerance, after moving the map into the reference frame.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/mapping/occupancy_grid.h"

namespace twintag::evaluation {

struct MapComparisonOptions {
  double tolerance_m = 0.10;
  std::string Check() const;
};

struct MapComparison {
  long map_occupied = 0;           // Occupied cells of the built map.
  long map_near_truth = 0;         // ...within tolerance of an occupied reference cell.
  long truth_observed = 0;         // Reference cells hit by the recording's beams, from the true poses.
  long truth_in_map = 0;           // ...within tolerance of an occupied cell of the built map.
  long map_free = 0;               // Free cells of the built map.
  long free_inside_obstacles = 0;  // ...farther than tolerance from the reference's free space (its free
                                   // cells and the wall cells bordering them), in an obstacle;
  long free_beyond_walls = 0;      // ...or where the reference is not free (beyond its outer walls).
  double precision = 0.0;
  double recall = 0.0;
  // Where each kind of error lies, as cell centres in the reference frame.
  std::vector<Eigen::Vector2d> false_occupied_in_truth;
  std::vector<Eigen::Vector2d> missed_walls_in_truth;
  std::vector<Eigen::Vector2d> free_inside_obstacles_in_truth;
  std::vector<Eigen::Vector2d> free_beyond_walls_in_truth;
};

// `truth_from_map` moves map-frame points into the reference frame (a SLAM
// map starts wherever the robot did). Recall counts only the reference walls
// the scans actually hit: every beam endpoint of `scans`, placed with the
// ground-truth pose at the scan's time, marks the reference cell it lands in
// (a wall the laser never saw cannot be in any map).
MapComparison CompareMaps(const mapping::OccupancyGrid& map, const mapping::OccupancyGrid& truth,
                          const Pose2& truth_from_map, const LaserSpec& laser, const std::vector<Scan>& scans,
                          const std::vector<TimedPose2>& ground_truth, const MapComparisonOptions& options);

// A picture of the comparison on the reference map (PNG, written
// atomically): the reference in grey, the built map's walls near a true wall
// in black, its other walls red, true walls it missed blue, free cells inside
// an obstacle magenta and beyond the outer walls orange (each error drawn a
// few pixels wide so that a single cell shows).
void WriteMapComparisonImage(const std::string& path, const mapping::OccupancyGrid& map,
                             const mapping::OccupancyGrid& truth, const Pose2& truth_from_map,
                             const MapComparison& comparison);

}  // namespace twintag::evaluation
