#pragma once
// Where a dual-tag start-up is possible: for each free cell of the map and
// each robot heading, whether the camera (its model and mounting) would see
// both tags of some pair, in range, facing it and in line of sight through
// the map. Tells a commissioning engineer where the next tag pair should go.

#include <string>
#include <utility>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::qa {

struct CoverageOptions {
  int headings = 36;    // Robot headings per cell (every 10 deg).
  int cell_stride = 2;  // Evaluate every n-th map cell in x and y (n x n blocks).
  // Detection range from the image: a tag is usable while one bit cell spans
  // at least this many pixels (tag36h11 decodes to about 1.8 px per cell; 3 px
  // keeps the corners accurate enough for a fix). max_range_m > 0 caps it.
  double min_pixels_per_cell = 3.0;
  double max_range_m = 0.0;
  double max_view_angle_deg = 60.0;  // Line of sight against the tag's normal.
  double image_margin_px = 4.0;      // All four corners this far inside the image.

  std::string Check() const;  // Empty if valid, else the reason.
};

struct PairCoverage {
  std::pair<int, int> ids;
  double area_m2 = 0.0;  // Free area from which this pair gives a start (some heading).
};

struct CoverageResult {
  // Per map cell (row-major, row 0 at the bottom like the grid): share of
  // headings with a dual-tag start, or -1 for cells that are not free.
  std::vector<float> share;
  int width = 0, height = 0;
  double free_area_m2 = 0.0;
  double covered_area_m2 = 0.0;      // Free cells with a start from some heading.
  double heading_weighted_m2 = 0.0;  // Sum of area x heading share.
  double max_range_m = 0.0;          // The range used (per tag size, the largest).
  std::vector<PairCoverage> pairs;
  std::vector<std::string> warnings;  // Pairs naming tags that are missing, etc.
  double seconds = 0.0;
};

// base_from_camera: the camera mounting on the robot (dataset.yaml).
CoverageResult ComputeCoverage(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                               const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                               const CoverageOptions& options);

// coverage.png (the map, free cells shaded by the share of headings, tags and
// pairs drawn) and coverage.json into `out_dir` (created), each atomically.
void WriteCoverage(const std::string& out_dir, const mapping::OccupancyGrid& map,
                   const tagdb::TagDatabase& database, const CoverageOptions& options,
                   const CoverageResult& result);

}  // namespace twintag::qa
