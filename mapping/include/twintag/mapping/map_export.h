#pragma once
// The map folder: trajectory.tum, map.bt (OctoMap), map.yaml + map.pgm (its
// slice at the laser height, nav2 trinary) and map.png (a preview with the
// trajectory and the accepted loop closures).

#include <string>

#include "twintag/common/dataset.h"
#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

struct MapExportOptions {
  double resolution_m = 0.05;
  double max_range_m = 30.0;           // Ray length for free space.
  double insert_min_distance_m = 0.1;  // Scans inserted into the OctoMap: motion filter.
  double insert_min_angle_rad = 0.1;
  bool overwrite = false;

  std::string Check() const;
};

struct MapExportSummary {
  int scans_inserted = 0;
  int width = 0, height = 0;
  long occupied_cells = 0, free_cells = 0;
  double octree_memory_mb = 0.0;
  double seconds = 0.0;
};

// Writes the folder atomically (all files or none).
MapExportSummary WriteMapFolder(const std::string& out_dir, const Dataset& dataset,
                                const MapBuildResult& result, const MapExportOptions& options);

}  // namespace twintag::mapping
