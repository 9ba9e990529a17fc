#include "twintag/localization/likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "twintag/localization/sensor_model.h"

namespace twintag::localization {
namespace {

mapping::OccupancyGrid RandomGrid(int w, int h, double occupied_share, uint64_t seed) {
  mapping::OccupancyGrid grid(w, h, 0.05, Pose2(-1.0, 2.0, 0.0));
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occupied(occupied_share);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) grid.set(c, r, occupied(rng) ? mapping::kOccupied : mapping::kFree);
  }
  return grid;
}

// The transform is exact: equal to brute force over all occupied cells, to
// the 16-bit quantization.
TEST(DistanceField, EqualsBruteForce) {
  for (const double share : {0.002, 0.02, 0.2}) {
    const mapping::OccupancyGrid grid = RandomGrid(61, 47, share, 11);
    const double max_distance = 1.0;
    const DistanceField field = DistanceField::Build(grid, max_distance);
    const double quantum = max_distance / DistanceField::kMaxCode;
    for (int r = 0; r < grid.height(); ++r) {
      for (int c = 0; c < grid.width(); ++c) {
        double best = 1e9;
        for (int rr = 0; rr < grid.height(); ++rr) {
          for (int cc = 0; cc < grid.width(); ++cc) {
            if (grid.IsOccupied(cc, rr)) best = std::min(best, std::hypot(cc - c, rr - r) * 0.05);
          }
        }
        const double expected = std::min(best, max_distance);
        ASSERT_NEAR(field.CodeToMetres(field.code(c, r)), expected, quantum) << "cell " << c << "," << r;
      }
    }
  }
}

TEST(DistanceField, EmptyMapIsAllFarAndMemoryIsTwoBytesPerCell) {
  mapping::OccupancyGrid grid(100, 80, 0.05, Pose2());
  const DistanceField field = DistanceField::Build(grid, 2.0);
  EXPECT_EQ(field.code(50, 40), DistanceField::kMaxCode);
  EXPECT_LE(field.MemoryBytes(), 2u * 100u * 80u);
  EXPECT_DOUBLE_EQ(field.DistanceAt({100.0, 100.0}), 2.0);  // Outside the map.
  EXPECT_THROW(DistanceField::Build(grid, 0.0), std::invalid_argument);
}

TEST(DistanceField, HonoursTheMapOrigin) {
  mapping::OccupancyGrid grid(40, 40, 0.1, Pose2(-2.0, -2.0, 0.0));
  const Eigen::Vector2i wall = grid.CellOf({0.0, 0.0});
  grid.set(wall.x(), wall.y(), mapping::kOccupied);
  const DistanceField field = DistanceField::Build(grid, 5.0);
  EXPECT_NEAR(field.DistanceAt({0.04, 0.04}), 0.0, 1e-3);
  EXPECT_NEAR(field.DistanceAt({1.05, 0.05}), 1.0, 1e-3);
}

TEST(ScanFit, CountsEndPointsNearObstacles) {
  mapping::OccupancyGrid grid(100, 100, 0.05, Pose2(-2.5, -2.5, 0.0));
  for (int r = 0; r < 100; ++r) grid.set(90, r, mapping::kOccupied);  // Wall at x = 2.025.
  const DistanceField field = DistanceField::Build(grid, 2.0);
  LaserSpec laser;
  laser.angle_min_rad = -0.2;
  laser.angle_increment_rad = 0.01;
  laser.beams = 41;
  laser.range_max_m = 10.0;
  Scan scan;
  for (int i = 0; i < laser.beams; ++i)
    scan.ranges_m.push_back(static_cast<float>(2.025 / std::cos(laser.BearingOf(i))));
  scan.ranges_m[3] = std::nanf("");
  scan.ranges_m[4] = std::numeric_limits<float>::infinity();
  const ScanBeams beams = SelectBeams(scan, laser, {0, 0.05, 10.0});
  EXPECT_EQ(beams.end_in_base.size(), 39u);
  EXPECT_EQ(beams.no_return, 1);
  EXPECT_DOUBLE_EQ(ScanFit(field, beams, Pose2(), 0.1), 1.0);
  EXPECT_LT(ScanFit(field, beams, Pose2(-0.5, 0.0, 0.0), 0.1), 0.05);
  LikelihoodFieldModel model(&field, {}, 10.0);
  EXPECT_GT(model.Likelihood(beams, Pose2()), model.Likelihood(beams, Pose2(-0.3, 0.0, 0.0)));
}

TEST(BeamModel, CastsRaysAndPrefersTheTruePose) {
  mapping::OccupancyGrid grid(200, 200, 0.05, Pose2(-5.0, -5.0, 0.0));
  std::fill(grid.mutable_cells().begin(), grid.mutable_cells().end(), mapping::kFree);
  for (int i = 0; i < 200; ++i) {
    grid.set(i, 0, mapping::kOccupied), grid.set(i, 199, mapping::kOccupied);
    grid.set(0, i, mapping::kOccupied), grid.set(199, i, mapping::kOccupied);
  }
  for (int i = 120; i < 140; ++i) grid.set(i, 130, mapping::kOccupied);  // A shelf breaks the symmetry.
  const BeamModel model(&grid, {});
  EXPECT_NEAR(model.CastRay({0.0, 0.0}, 0.0, 30.0), 4.95, 0.05);  // The wall cell at x = 4.95..5.0.
  LaserSpec laser;
  laser.angle_min_rad = -3.1;
  laser.angle_increment_rad = 0.1;
  laser.beams = 62;
  laser.range_max_m = 30.0;
  const Pose2 truth(0.3, -0.2, 0.4);
  Scan scan;
  for (int i = 0; i < laser.beams; ++i) {
    scan.ranges_m.push_back(
        static_cast<float>(model.CastRay(truth.translation(), truth.yaw + laser.BearingOf(i), 30.0)));
  }
  const ScanBeams beams = SelectBeams(scan, laser, {0, 0.05, 30.0});
  const double at_truth = model.Likelihood(beams, truth);
  for (const Pose2 off : {Pose2(0.5, -0.2, 0.4), Pose2(0.3, 0.2, 0.4), Pose2(0.3, -0.2, 0.6)}) {
    EXPECT_GT(at_truth, model.Likelihood(beams, off));
  }
}

// An interleaved beam grid (a CARMEN log whose start angle moves by quarter
// steps): a scan measured every 4th beam, from beam 1. A stride of 4 would
// land on none of them; each window takes its first measured beam.
TEST(SelectBeams, TakesEachWindowsFirstMeasuredBeam) {
  LaserSpec laser;
  laser.angle_min_rad = -1.0;
  laser.angle_increment_rad = 0.01;
  laser.beams = 201;
  laser.range_max_m = 30.0;
  Scan scan;
  scan.ranges_m.assign(laser.beams, NAN);
  for (int i = 1; i < laser.beams; i += 4) scan.ranges_m[i] = 2.0f + 0.001f * i;
  const ScanBeams beams = SelectBeams(scan, laser, {51, 0.05, 30.0});  // Step (201 - 1) / 50 = 4.
  ASSERT_EQ(beams.range_m.size(), 50u);
  for (size_t k = 0; k < beams.range_m.size(); ++k) {
    const int beam = static_cast<int>(std::lround((beams.range_m[k] - 2.0f) / 0.001f));
    EXPECT_EQ(beam % 4, 1);
    EXPECT_NEAR(beams.bearing_in_base[k], laser.BearingOf(beam), 1e-6);
  }
}

}  // namespace
}  // namespace twintag::localization
