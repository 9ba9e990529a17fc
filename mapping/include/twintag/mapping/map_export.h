#pragma once
// The map folder: trajectory.tum, map.yaml + map.pgm (nav2 trinary, the
// free-space policy of occupancy_integration.h), map.bt (OctoMap: the same
// cells, one voxel thick at the laser height) and map.png (a preview: the map
// and the trajectory; the accepted loop closures on request); a recording with breaks adds
// pieces.csv (every piece, how it came into the map or why not) and
// piece_N.tum for each piece kept apart.

#include <string>

#include "twintag/common/dataset.h"
#include "twintag/mapping/map_builder.h"
#include "twintag/mapping/occupancy_integration.h"

namespace twintag::mapping {

struct MapExportOptions {
  OccupancyIntegrationOptions occupancy;  // The free-space policy (occupancy_integration.h).
  bool overwrite = false;
  // map.png draws every accepted loop closure as a line from scan to scan:
  // for checking the closures, at the cost of seeing the map.
  bool draw_closures = false;

  std::string Check() const;
};

struct MapExportSummary {
  OccupancyIntegrationSummary occupancy;
  int width = 0, height = 0;
  double octree_memory_mb = 0.0;
  double seconds = 0.0;
};

// Writes the folder atomically (all files or none).
MapExportSummary WriteMapFolder(const std::string& out_dir, const Dataset& dataset,
                                const MapBuildResult& result, const MapExportOptions& options);

}  // namespace twintag::mapping
