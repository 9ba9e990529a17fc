// The scan refinement's information: what a scan says about each direction
// of the pose. A corridor leaves its length to the odometry; a room's corner
// pins all three; and the motion model's covariance is the particles' spread.
#include "twintag/localization/scan_refiner.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>

#include "twintag/common/angles.h"
#include "twintag/localization/motion_model.h"

namespace twintag::localization {
namespace {

constexpr double kResolution = 0.05;

// Walls along y = 0 and y = 2.4 from x = 0 to 20 (and, with `end_wall`, x = 4).
mapping::OccupancyGrid WallsGrid(bool end_wall) {
  mapping::OccupancyGrid grid(400, 48 + 2, kResolution, Pose2(0.0, -0.05, 0.0));
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) grid.set(c, r, mapping::kFree);
  }
  for (int c = 0; c < grid.width(); ++c) {
    grid.set(c, 0, mapping::kOccupied);
    grid.set(c, grid.height() - 1, mapping::kOccupied);
  }
  if (end_wall) {
    for (int r = 0; r < grid.height(); ++r)
      grid.set(static_cast<int>(4.0 / kResolution), r, mapping::kOccupied);
  }
  return grid;
}

// End points of beams from `map_from_base` onto the walls (ray cast on the grid).
ScanBeams CastBeams(const mapping::OccupancyGrid& grid, const Pose2& map_from_base) {
  ScanBeams beams;
  for (int i = 0; i < 180; ++i) {
    const double bearing = -kPi / 2 + kPi * (i + 0.5) / 180.0;
    const Eigen::Vector2d direction(std::cos(map_from_base.yaw + bearing),
                                    std::sin(map_from_base.yaw + bearing));
    for (double range = 0.05; range < 8.0; range += 0.005) {
      const Eigen::Vector2d p = Eigen::Vector2d(map_from_base.x, map_from_base.y) + range * direction;
      const Eigen::Vector2i cell = grid.CellOf(p);
      if (!grid.InBounds(cell.x(), cell.y())) break;
      if (grid.IsOccupied(cell.x(), cell.y())) {
        beams.range_m.push_back(static_cast<float>(range));
        beams.bearing_in_base.push_back(static_cast<float>(bearing));
        beams.end_in_base.push_back(Eigen::Vector2f(static_cast<float>(range * std::cos(bearing)),
                                                    static_cast<float>(range * std::sin(bearing))));
        break;
      }
    }
  }
  return beams;
}

double SigmaAlong(const Eigen::Matrix3d& information, const Eigen::Vector3d& direction) {
  // The marginal standard deviation along a direction; infinite without information.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(information);
  double variance = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double along = eigen.eigenvectors().col(k).dot(direction);
    if (along * along < 1e-12) continue;
    if (eigen.eigenvalues()[k] <= 1e-9) return INFINITY;
    variance += along * along / eigen.eigenvalues()[k];
  }
  return std::sqrt(variance);
}

TEST(ScanRefiner, ACorridorConstrainsAcrossAndYawButNotAlong) {
  const mapping::OccupancyGrid grid = WallsGrid(false);
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ScanRefiner refiner(&field, ScanRefinerOptions());
  const Pose2 pose(10.0, 1.2, 0.0);
  const Eigen::Matrix3d information = refiner.Information(CastBeams(grid, pose), pose);
  const double along = SigmaAlong(information, Eigen::Vector3d::UnitX());
  const double across = SigmaAlong(information, Eigen::Vector3d::UnitY());
  const double yaw = SigmaAlong(information, Eigen::Vector3d::UnitZ());
  std::printf("corridor: sigma along %.3g m, across %.4f m, yaw %.5f rad\n", along, across, yaw);
  EXPECT_GT(along, 1.0);      // Nothing along it (the wall's cells give a little ripple).
  EXPECT_LT(across, 0.0015);  // ~170 points on two walls: 1.0 mm measured.
  EXPECT_LT(yaw, 0.0007);     // 0.46 mrad measured.
}

TEST(ScanRefiner, AnEndWallPinsTheLengthToo) {
  const mapping::OccupancyGrid grid = WallsGrid(true);
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ScanRefiner refiner(&field, ScanRefinerOptions());
  const Pose2 pose(6.0, 1.2, kPi);  // Facing the end wall 2 m away.
  const Eigen::Matrix3d information = refiner.Information(CastBeams(grid, pose), pose);
  const double along = SigmaAlong(information, Eigen::Vector3d::UnitX());
  std::printf("end wall: sigma along %.4f m\n", along);
  EXPECT_LT(along, 0.002);  // 1.2 mm measured.
}

TEST(ScanRefiner, PointsOffEveryWallCarryNoInformation) {
  const mapping::OccupancyGrid grid = WallsGrid(true);
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ScanRefiner refiner(&field, ScanRefinerOptions());
  const Pose2 truth(6.0, 1.2, kPi);
  const ScanBeams beams = CastBeams(grid, truth);
  // Half a metre along: the end wall's points float in free space.
  const Eigen::Matrix3d information = refiner.Information(beams, Pose2(6.5, 1.2, kPi));
  EXPECT_GT(SigmaAlong(information, Eigen::Vector3d::UnitX()), 1.0);
}

// The motion model's covariance is the spread of the particles it moves.
TEST(MotionModel, CovarianceIsTheParticlesSpread) {
  MotionNoise noise;
  noise.alpha1 = 0.05;
  noise.alpha2 = 0.02;
  noise.alpha3 = 0.1;
  noise.alpha4 = 0.03;
  noise.alpha5 = 0.04;
  const Pose2 before(1.0, 2.0, 0.3), after(1.3, 2.1, 0.45);
  const double heading = 1.1;
  const DiffDriveMotionModel diff(noise);
  const OmniMotionModel omni(noise);
  for (const MotionModel* model :
       {static_cast<const MotionModel*>(&diff), static_cast<const MotionModel*>(&omni)}) {
    std::vector<Particle> particles(20000);
    for (Particle& p : particles) p.map_from_base = Pose2(5.0, -1.0, heading);
    std::mt19937_64 rng(7);
    model->Sample(before, after, &particles, &rng);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Particle& p : particles)
      mean += Eigen::Vector3d(p.map_from_base.x, p.map_from_base.y, p.map_from_base.yaw);
    mean /= particles.size();
    Eigen::Matrix3d sampled = Eigen::Matrix3d::Zero();
    for (const Particle& p : particles) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(p.map_from_base.x, p.map_from_base.y, p.map_from_base.yaw) - mean;
      sampled += d * d.transpose();
    }
    sampled /= particles.size();
    const Eigen::Matrix3d predicted = model->Covariance(before, after, heading);
    std::printf("relative difference %.4f\n", (sampled - predicted).norm() / predicted.norm());
    // Sampling error of 20000 draws plus the linearization: 1.5-1.9% measured.
    EXPECT_LT((sampled - predicted).norm(), 0.035 * predicted.norm()) << "sampled\n"
                                                                      << sampled << "\npredicted\n"
                                                                      << predicted;
  }
}

}  // namespace
}  // namespace twintag::localization
