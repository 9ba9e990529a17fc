#pragma once
// Small worlds for unit tests, so a test of the localizer or a matcher does
// not have to simulate a recording: a tiny room as an occupancy grid, scans
// ray-cast in it, tag sightings from a pose, and SE(2) / SE(3) matchers.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/pose2.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::testing {

// A 10 x 7 m room with an L-shaped notch and two boxes (no symmetry), 0.05 m
// cells, walls one cell thick, a 0.5 m unknown margin outside.
mapping::OccupancyGrid TinyRoom();

// A 270 deg, 181-beam laser at the base origin, 0.05..12 m.
LaserSpec TinyLaser();

// Ranges ray-cast on the grid from the laser at map_from_base (inf where
// nothing is hit within range_max); Gaussian range noise with rng.
Scan SynthesizeScan(const mapping::OccupancyGrid& grid, const LaserSpec& laser, const Pose2& map_from_base,
                    double t, double noise_sigma_m = 0.0, std::mt19937_64* rng = nullptr);

// Tag pairs on the room's walls, facing into it, 0.6 m high, 0.16 m tags.
tagdb::TagDatabase TinyRoomTags();

struct TagViewOptions {
  Eigen::Vector3d camera_in_base{0.15, 0.0, 0.45};
  double max_distance_m = 5.0;
  double half_fov_rad = 0.6;        // About the C920's horizontal half angle.
  double position_sigma_m = 0.004;  // Stated (and applied, with rng) per axis.
};

// What the camera on a robot at map_from_base measures of every tag in front
// of it, within range, seen from its front face: base_from_tag with its
// covariance, as MeasureTags makes them from detections.
std::vector<localization::TagObservation> SynthesizeTagView(const tagdb::TagDatabase& database,
                                                            const Pose2& map_from_base,
                                                            const TagViewOptions& options = {},
                                                            std::mt19937_64* rng = nullptr);

// gtest matchers: EXPECT_TRUE(PoseNear(a, b, 0.01, 0.005)).
::testing::AssertionResult PoseNear(const Pose2& actual, const Pose2& expected, double tolerance_m,
                                    double tolerance_rad);
::testing::AssertionResult IsometryNear(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                                        double tolerance_m, double tolerance_rad);

}  // namespace twintag::testing
