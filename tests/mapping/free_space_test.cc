// The free-space policy: no-return beams mark no obstacle and do not clear
// past walls, misses never erase a hit, and the map comparison counts free
// cells where no robot can be.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "twintag/evaluation/map_comparison.h"
#include "twintag/mapping/occupancy_integration.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {
namespace {

using evaluation::CompareMaps;
using evaluation::MapComparison;
using evaluation::MapComparisonOptions;

constexpr double kResolutionM = 0.05;
constexpr double kLengthToleranceM = 1e-4;

// One laser beam per entry of `ranges`, every `increment` radians from 0.
LaserSpec FanLaser(int beams, double increment_rad) {
  LaserSpec laser;
  laser.beams = beams;
  laser.angle_min_rad = 0.0;
  laser.angle_increment_rad = increment_rad;
  laser.range_min_m = 0.05;
  laser.range_max_m = 30.0;
  return laser;
}

FilteredScan OneScan(std::vector<Eigen::Vector2f> hits, std::vector<Eigen::Vector2f> misses) {
  FilteredScan scan;
  scan.hits_in_base = std::move(hits);
  scan.misses_in_base = std::move(misses);
  return scan;
}

int8_t CellAt(const OccupancyGrid& grid, double x, double y) {
  const Eigen::Vector2i c = grid.CellOf({x, y});
  return grid.InBounds(c.x(), c.y()) ? grid.at(c.x(), c.y()) : static_cast<int8_t>(kUnknown);
}

TEST(ScanPreprocessing, ShortDropoutRunsClearOnlyToTheirNeighbours) {
  const LaserSpec laser = FanLaser(12, 0.01);
  Scan scan;
  // Returns at 3 m with a one-beam dropout (index 2), a four-beam run
  // (5..8), and a dropout at the end of the scan (11).
  scan.ranges_m = {3.0f,     3.2f,     INFINITY, 3.4f, 3.0f, INFINITY,
                   INFINITY, INFINITY, INFINITY, 3.0f, 3.0f, INFINITY};
  ScanFilterOptions options;
  options.voxel_size_m = 0.0;
  const FilteredScan filtered = FilterScan(scan, laser, options);
  ASSERT_EQ(filtered.misses_in_base.size(), 6u);
  // Between 3.2 and 3.4 m: up to the nearer, less the margin.
  EXPECT_NEAR(filtered.misses_in_base[0].norm(), 3.2 - options.dropout_margin_m, kLengthToleranceM);
  // A run longer than dropout_max_run_beams is open space, as is a run
  // without a return on both sides.
  for (size_t i = 1; i < 6; ++i) {
    EXPECT_NEAR(filtered.misses_in_base[i].norm(), options.missing_data_ray_length_m, kLengthToleranceM) << i;
  }
  options.dropout_max_run_beams = 0;
  EXPECT_NEAR(FilterScan(scan, laser, options).misses_in_base[0].norm(), options.missing_data_ray_length_m,
              kLengthToleranceM);
}

TEST(OccupancyIntegration, ANoReturnRayClearsButMarksNoObstacle) {
  const std::vector<TimedPose2> poses = {{0.0, Pose2(0.02, 0.02, 0.0)}};
  const OccupancyGrid grid = IntegrateScans(poses, {OneScan({}, {{3.0f, 0.0f}})}, Pose2(), {});
  long occupied = 0;
  for (int8_t v : grid.cells()) occupied += v == kOccupied;
  EXPECT_EQ(occupied, 0);
  EXPECT_EQ(CellAt(grid, 1.5, 0.02), kFree);
  EXPECT_EQ(CellAt(grid, 3.02, 0.02), kFree);  // Its end is cleared too, not made an obstacle.
}

TEST(OccupancyIntegration, NoReturnRaysStopAtWallsSeenFromAnywhere) {
  // A wall at x = 2 m seen by the second scan; the first scan's no-return ray
  // crosses it: the ray stops at the wall all the same.
  std::vector<Eigen::Vector2f> wall;
  for (double y = -1.0; y <= 1.0; y += 0.02) wall.emplace_back(2.0f, static_cast<float>(y));
  const std::vector<TimedPose2> poses = {{0.0, Pose2(0.5, 0.3, 0.0)}, {1.0, Pose2(0.0, 0.0, 0.0)}};
  OccupancyIntegrationSummary summary;
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  const OccupancyGrid grid =
      IntegrateScans(poses, {OneScan({}, {{4.0f, 0.0f}}), OneScan(wall, {})}, Pose2(), options, &summary);
  EXPECT_EQ(summary.no_return_rays, 1);
  EXPECT_EQ(summary.no_return_rays_stopped, 1);
  EXPECT_EQ(CellAt(grid, 1.0, 0.3), kFree);
  EXPECT_EQ(CellAt(grid, 2.0, 0.3), kOccupied);
  EXPECT_EQ(CellAt(grid, 3.0, 0.3), kUnknown);
}

TEST(OccupancyIntegration, ADiagonalWallStopsARayBetweenItsCells) {
  // Wall cells touching only at corners, along y = x; a no-return ray across.
  std::vector<Eigen::Vector2f> wall;
  for (int k = 0; k < 40; ++k) {
    const float c = static_cast<float>((k + 0.5) * kResolutionM);
    wall.emplace_back(c, c);
  }
  const std::vector<TimedPose2> poses = {{0.0, Pose2(1.675, 0.425, 0.0)}, {1.0, Pose2()}};
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  // From below the wall, diagonally up-left through it.
  const OccupancyGrid grid =
      IntegrateScans(poses, {OneScan({}, {{-1.5f, 1.5f}}), OneScan(wall, {})}, Pose2(0.0, 0.0, 0.0), options);
  const Eigen::Vector2i sensor = grid.CellOf({1.675, 0.425});
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      const Eigen::Vector2d p = grid.CenterOf(col, row);
      if (p.y() > p.x() + 1.5 * kResolutionM && grid.IsFree(col, row)) {
        ADD_FAILURE() << "free beyond the wall at " << p.transpose() << " (sensor cell " << sensor.transpose()
                      << ")";
      }
    }
  }
}

TEST(OccupancyIntegration, GrazingRaysDoNotDotAWall) {
  // A wall along y = 1 hit once from below, then passed by 50 returns from
  // far along it, whose rays run inside the wall's cells: none is erased.
  std::vector<Eigen::Vector2f> wall;
  for (double x = 0.0; x <= 2.0; x += 0.02) wall.emplace_back(static_cast<float>(x), 1.0f);
  std::vector<Eigen::Vector2f> grazing;
  for (int i = 0; i < 50; ++i) grazing.emplace_back(10.0f, static_cast<float>(-0.02 + 0.0008 * i));
  const std::vector<TimedPose2> poses = {{0.0, Pose2()}, {1.0, Pose2(-4.0, 1.02, 0.0)}};
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  const OccupancyGrid grid =
      IntegrateScans(poses, {OneScan(wall, {}), OneScan(grazing, {})}, Pose2(), options);
  for (double x = 0.01; x < 2.0; x += kResolutionM) EXPECT_EQ(CellAt(grid, x, 1.0), kOccupied) << x;
}

// A wall at x = 2 m seen by three scans; a fourth scan's return lands 1 m
// behind it (a pose a little off at a grazing angle would do the same): its
// ray stops at the wall and opens nothing behind it.
TEST(OccupancyIntegration, AReturnBeyondAWallDoesNotOpenTheSpaceBehindIt) {
  std::vector<Eigen::Vector2f> wall;
  for (double y = -1.0; y <= 1.0; y += 0.02) wall.emplace_back(2.0f, static_cast<float>(y));
  const std::vector<TimedPose2> poses = {
      {0.0, Pose2()}, {1.0, Pose2(0.0, 0.1, 0.0)}, {2.0, Pose2(0.0, 0.2, 0.0)}, {3.0, Pose2(0.0, 0.3, 0.0)}};
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  OccupancyIntegrationSummary summary;
  const OccupancyGrid grid = IntegrateScans(
      poses, {OneScan(wall, {}), OneScan(wall, {}), OneScan(wall, {}), OneScan({{3.0f, 0.0f}}, {})}, Pose2(),
      options, &summary);
  EXPECT_EQ(CellAt(grid, 1.0, 0.32), kFree);
  EXPECT_EQ(CellAt(grid, 2.0, 0.32), kOccupied);
  EXPECT_EQ(CellAt(grid, 2.5, 0.32), kUnknown);
  EXPECT_EQ(summary.return_rays_through_walls, 1);
}

// Where a person stood (two returns) and many rays later passed through:
// not a wall, so the space behind it is seen as before; the cell itself
// keeps its returns (a miss never overrides a hit).
TEST(OccupancyIntegration, WhereAPersonStoodCastsNoShadow) {
  const std::vector<TimedPose2> poses = {{0.0, Pose2()}, {1.0, Pose2(0.0, 0.0, 0.01)}};
  std::vector<Eigen::Vector2f> through;
  for (int i = 0; i < 10; ++i) through.emplace_back(4.0f, static_cast<float>(0.0005 * i));
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  const OccupancyGrid grid = IntegrateScans(
      poses, {OneScan({{2.02f, 0.02f}, {2.03f, 0.03f}}, {}), OneScan(through, {})}, Pose2(), options);
  EXPECT_EQ(CellAt(grid, 2.02, 0.02), kOccupied);
  EXPECT_EQ(CellAt(grid, 3.0, 0.02), kFree);
}

// One return in a cell that 30 rays cross: occupied when one return is
// enough, unknown (never free) when it takes two.
TEST(OccupancyIntegration, ACellWithTooFewReturnsIsUnknownNeverFree) {
  const std::vector<TimedPose2> poses = {{0.0, Pose2()}, {1.0, Pose2(0.0, 0.51, 0.0)}};
  std::vector<Eigen::Vector2f> through;
  for (int i = 0; i < 30; ++i) through.emplace_back(4.0f, static_cast<float>(0.0005 * i));
  OccupancyIntegrationOptions options;
  options.insert_min_distance_m = 0.0;
  const std::vector<FilteredScan> scans = {OneScan({{2.02f, 0.52f}}, {}), OneScan(through, {})};
  options.min_hits = 1;
  EXPECT_EQ(CellAt(IntegrateScans(poses, scans, Pose2(), options), 2.02, 0.52), kOccupied);
  options.min_hits = 2;
  const OccupancyGrid strict = IntegrateScans(poses, scans, Pose2(), options);
  EXPECT_EQ(CellAt(strict, 2.02, 0.52), kUnknown);
  EXPECT_EQ(CellAt(strict, 1.02, 0.52), kFree);
}

TEST(OccupancyIntegration, RejectsMismatchedInputAndBadOptions) {
  EXPECT_THROW(IntegrateScans({{0.0, Pose2()}}, {}, Pose2(), {}), std::exception);
  OccupancyIntegrationOptions options;
  options.min_hits = 0;
  EXPECT_FALSE(options.Check().empty());
}

TEST(ProbabilityGrid, NoReturnRaysStopAtOccupiedCells) {
  ProbabilityGrid grid;
  const Eigen::Vector2f sensor(0.02f, 0.02f);
  grid.InsertScan({{2.0f, 0.02f}}, {}, sensor);
  // A no-return ray through the wall: the wall stays, nothing behind it is seen.
  for (int i = 0; i < 20; ++i) grid.InsertScan({}, {{4.0f, 0.02f}}, sensor);
  EXPECT_GT(grid.Probability(grid.CellOf({2.0f, 0.02f})), 0.5f);
  EXPECT_FALSE(grid.IsKnown(grid.CellOf({3.0f, 0.02f})));
  EXPECT_LT(grid.Probability(grid.CellOf({1.0f, 0.02f})), 0.45f);
}

// Returns farther on, through a wall cell: by default (matching) the misses
// clear it, as a person who walked away; with misses_keep_hits they do not.
TEST(ProbabilityGrid, MissesClearHitsUnlessTheyKeepThem) {
  for (const bool keep : {false, true}) {
    ProbabilityGridOptions options;
    options.misses_keep_hits = keep;
    ProbabilityGrid grid(options);
    const Eigen::Vector2f sensor(0.02f, 0.02f);
    grid.InsertScan({{2.0f, 0.02f}}, {}, sensor);
    for (int i = 0; i < 20; ++i) grid.InsertScan({{3.5f, 0.02f}}, {}, sensor);
    EXPECT_EQ(grid.Probability(grid.CellOf({2.0f, 0.02f})) > 0.5f, keep);
  }
}

// A finished submap answers as before, in a sixth of the memory.
TEST(ProbabilityGrid, FinishKeepsTheAnswersInLessMemory) {
  constexpr float kCodeToleranceP = 1e-5f;
  ProbabilityGrid grid;
  std::vector<Eigen::Vector2f> wall;
  for (float y = -1.0f; y <= 1.0f; y += 0.02f) wall.emplace_back(3.0f, y);
  for (int i = 0; i < 7; ++i) grid.InsertScan(wall, {{0.0f, 2.5f}}, {0.02f, 0.02f});
  std::vector<std::pair<Eigen::Vector2i, float>> before;
  std::vector<bool> known_before;
  for (int y = -30; y <= 60; ++y) {
    for (int x = -10; x <= 70; ++x) {
      before.emplace_back(Eigen::Vector2i(x, y), grid.Probability({x, y}));
      known_before.push_back(grid.IsKnown({x, y}));
    }
  }
  const size_t bytes_before = grid.MemoryBytes();
  grid.Finish();
  EXPECT_TRUE(grid.finished());
  EXPECT_LT(grid.MemoryBytes() * 6, bytes_before);
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(grid.Probability(before[i].first), before[i].second, kCodeToleranceP)
        << before[i].first.transpose();
    EXPECT_EQ(grid.IsKnown(before[i].first), known_before[i]) << before[i].first.transpose();
  }
  EXPECT_THROW(grid.InsertScan(wall, {}, {0.02f, 0.02f}), std::logic_error);
}

// A 4 x 3 m reference room (free inside, a 1 m box in the middle) and maps
// with a free cell in the box, beyond the wall, and just across the wall.
TEST(MapComparison, CountsFreeCellsInsideObstaclesAndBeyondWalls) {
  OccupancyGrid truth(100, 80, kResolutionM, Pose2(-0.5, -0.5, 0.0));
  for (int row = 0; row < truth.height(); ++row) {
    for (int col = 0; col < truth.width(); ++col) {
      const Eigen::Vector2d p = truth.CenterOf(col, row);
      const bool inside = p.x() > 0.0 && p.x() < 4.0 && p.y() > 0.0 && p.y() < 3.0;
      const bool wall = inside && (p.x() < 0.05 || p.x() > 3.95 || p.y() < 0.05 || p.y() > 2.95);
      const bool box = std::abs(p.x() - 2.0) < 0.5 && std::abs(p.y() - 1.5) < 0.5;
      truth.set(col, row, wall || box ? kOccupied : (inside ? kFree : kUnknown));
    }
  }
  const auto with_free_cell_at = [&](double x, double y) {
    OccupancyGrid map(100, 80, kResolutionM, Pose2(-0.5, -0.5, 0.0));
    map.set(map.CellOf({1.0, 1.0}).x(), map.CellOf({1.0, 1.0}).y(), kFree);  // Fine: in the room.
    map.set(map.CellOf({x, y}).x(), map.CellOf({x, y}).y(), kFree);
    return CompareMaps(map, truth, Pose2(), LaserSpec(), {}, {}, MapComparisonOptions());
  };
  const MapComparison in_box = with_free_cell_at(2.0, 1.5);
  EXPECT_EQ(in_box.map_free, 2);
  EXPECT_EQ(in_box.free_inside_obstacles, 1);
  EXPECT_EQ(in_box.free_beyond_walls, 0);
  const MapComparison outside = with_free_cell_at(-0.3, 1.5);
  EXPECT_EQ(outside.free_inside_obstacles, 0);
  EXPECT_EQ(outside.free_beyond_walls, 1);
  // Within the tolerance of the free space (one cell across the wall): not counted.
  const MapComparison at_wall = with_free_cell_at(-0.06, 1.5);
  EXPECT_EQ(at_wall.free_inside_obstacles + at_wall.free_beyond_walls, 0);
  // The box's surface cells border free space; two cells deep they do not.
  EXPECT_EQ(with_free_cell_at(1.52, 1.5).free_inside_obstacles, 0);
  EXPECT_EQ(with_free_cell_at(1.72, 1.5).free_inside_obstacles, 1);
}

}  // namespace
}  // namespace twintag::mapping
