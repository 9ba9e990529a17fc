// Whether a scan placed on a submap contradicts it (ray_contradiction.h).
#include "twintag/mapping/ray_contradiction.h"

#include <gtest/gtest.h>

#include <vector>

namespace twintag::mapping {
namespace {

constexpr double kFractionTolerance = 1e-12;

// A wall along x = 2 m from y = -1 to 1, seen from the origin often enough
// that its cells are sure and the floor before it free (40 misses: one is
// weak evidence, ProbabilityGridOptions::miss_probability).
ProbabilityGrid GridWithAWall() {
  ProbabilityGrid grid;
  std::vector<Eigen::Vector2f> wall;
  for (float y = -1.0f; y <= 1.0f; y += 0.025f) wall.emplace_back(2.0f, y);
  for (int i = 0; i < 40; ++i) grid.InsertScan(wall, {}, Eigen::Vector2f::Zero());
  return grid;
}

FilteredScan ScanOf(const std::vector<Eigen::Vector2f>& hits) {
  FilteredScan scan;
  scan.hits_in_base = hits;
  return scan;
}

TEST(RayContradiction, ReturnsOnTheWallAgreeAndReturnsBeyondOrBeforeItDoNot) {
  const ProbabilityGrid grid = GridWithAWall();
  const RayContradictionOptions options;
  const Eigen::Vector2f laser = Eigen::Vector2f::Zero();
  // On the wall: no contradiction.
  EXPECT_NEAR(FractionContradicted(grid, ScanOf({{2.0f, 0.0f}, {2.0f, 0.5f}}), laser, Pose2(), options), 0.0,
              kFractionTolerance);
  // Beyond it (the ray went through a sure wall) and on its free floor:
  // both contradict; a return in ground the grid never saw does not.
  EXPECT_NEAR(FractionContradicted(grid, ScanOf({{4.0f, 0.0f}, {1.0f, 0.0f}, {-3.0f, 0.0f}, {2.0f, 0.2f}}),
                                   laser, Pose2(), options),
              0.5, kFractionTolerance);
  // Within the margin before the return a wall cell is the return's own.
  EXPECT_NEAR(
      FractionContradicted(grid, ScanOf({{2.0f + 0.5f * static_cast<float>(options.wall_margin_m), 0.0f}}),
                           laser, Pose2(), options),
      0.0, kFractionTolerance);
  // The scan's pose counts: turned half round, the returns fall in unseen ground.
  EXPECT_NEAR(FractionContradicted(grid, ScanOf({{2.0f, 0.0f}}), laser, Pose2(0.0, 0.0, M_PI), options), 0.0,
              kFractionTolerance);
  EXPECT_NEAR(FractionContradicted(grid, ScanOf({{1.0f, 0.0f}}), laser, Pose2(1.0, 0.0, 0.0), options), 0.0,
              kFractionTolerance);
  EXPECT_NEAR(FractionContradicted(grid, ScanOf({{3.0f, 0.0f}}), laser, Pose2(0.5, 0.0, 0.0), options), 1.0,
              kFractionTolerance);
  EXPECT_EQ(FractionContradicted(grid, FilteredScan(), laser, Pose2(), options), 0.0);
}

}  // namespace
}  // namespace twintag::mapping
