// A simulated scan must agree with the truth map: every return lands on an
// occupied cell of the rasterised world.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "testing/temp_dir.h"
#include "twintag/sim/lidar_simulator.h"
#include "twintag/sim/trajectory_generator.h"
#include "twintag/sim/truth_map.h"
#include "twintag/sim/world.h"

namespace twintag::sim {
namespace {

constexpr double kMinOnOccupiedShare = 0.995;

bool NearOccupied(const mapping::OccupancyGrid& grid, const Eigen::Vector2d& point) {
  const Eigen::Vector2i c = grid.CellOf(point);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (grid.InBounds(c.x() + dx, c.y() + dy) && grid.IsOccupied(c.x() + dx, c.y() + dy)) return true;
    }
  }
  return false;
}

TEST(Lidar, ScanEndpointsLieOnOccupiedTruthCells) {
  World world = ReadWorld(twintag::testing::SourceDir() + "/data/worlds/factory.yaml", "fast");
  const TruthTrajectory truth = GenerateTrajectory(world.robot, world.source_file);
  std::vector<Eigen::Vector2d> seeds{world.robot.start.translation()};
  const mapping::OccupancyGrid grid = RasterizeTruthMap(world, 0.05, seeds);
  const LidarSimulator lidar(world, world.laser);
  std::mt19937_64 rng(3);
  long returns = 0, on_occupied = 0, exact_on_occupied = 0, exact_returns = 0;
  for (double t = 0.0; t < truth.duration(); t += 2.0) {
    const Pose2 map_from_laser = truth.PoseAt(t) * world.laser.spec.base_from_laser;
    const Scan scan = lidar.Simulate(t, truth.PoseAt(t), rng);
    ASSERT_EQ(static_cast<int>(scan.ranges_m.size()), world.laser.spec.beams);
    for (int i = 0; i < world.laser.spec.beams; ++i) {
      const double bearing = map_from_laser.yaw + world.laser.spec.BearingOf(i);
      const Eigen::Vector2d direction(std::cos(bearing), std::sin(bearing));
      const double exact = lidar.CastRay(map_from_laser.translation(), direction);
      if (std::isfinite(exact)) {
        ++exact_returns;
        exact_on_occupied += NearOccupied(grid, map_from_laser.translation() + exact * direction);
      }
      const float r = scan.ranges_m[i];
      if (!std::isfinite(r)) continue;
      ++returns;
      on_occupied += NearOccupied(grid, map_from_laser.translation() + r * direction);
    }
  }
  ASSERT_GT(returns, 1000);
  EXPECT_EQ(exact_on_occupied, exact_returns);  // Exact ray ends are always on the boundary.
  EXPECT_GE(static_cast<double>(on_occupied) / returns, kMinOnOccupiedShare);
  // An enclosed hall: almost every beam returns.
  EXPECT_GT(static_cast<double>(returns) / (exact_returns + 1), 0.99);
}

TEST(Lidar, ObstaclesBelowTheScanPlaneAreInvisible) {
  World world;
  Polygon pallet;
  pallet.points = {{1.0, -0.5}, {2.0, -0.5}, {2.0, 0.5}, {1.0, 0.5}};
  pallet.height_m = 0.1;  // Below the 0.3 m scan plane.
  world.polygons.push_back(pallet);
  Box wall;
  wall.center = {5.0, 0.0};
  wall.size = {0.2, 4.0};
  world.boxes.push_back(wall);
  const LidarSimulator lidar(world, world.laser);
  EXPECT_NEAR(lidar.CastRay({0.0, 0.0}, {1.0, 0.0}), 4.9, 1e-9);
}

}  // namespace
}  // namespace twintag::sim
