#pragma once
// The world rasterised into an occupancy grid, as the LiDAR's scan plane
// sees it: obstacles taller than the laser are occupied, space reachable
// from the robot's path is free, the rest unknown.

#include <vector>

#include "twintag/mapping/occupancy_grid.h"
#include "twintag/sim/world.h"

namespace twintag::sim {

mapping::OccupancyGrid RasterizeTruthMap(const World& world, double resolution_m,
                                         const std::vector<Eigen::Vector2d>& free_seeds_in_map);

}  // namespace twintag::sim
