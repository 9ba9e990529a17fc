// The refiner's cost surface is ceres::BiCubicInterpolator's interpolant
// (value and gradient), its Hessian is the gradient's derivative, and
// Newton's method on it converges in a few passes where Gauss-Newton needed
// fifteen.
#include "twintag/localization/closeness_surface.h"

#include <ceres/cubic_interpolation.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "twintag/common/angles.h"
#include "twintag/localization/scan_refiner.h"

namespace twintag::localization {
namespace {

constexpr double kResolution = 0.05;
constexpr double kSigma = 0.05;
constexpr double kPeak = 0.8;
// Two evaluations of one polynomial in another order.
constexpr double kSameInterpolant = 1e-12;
// Central differences (step 1e-6 m) of a cubic: truncation ~ step^2.
constexpr double kDifferenceTolerance = 1e-4;

// A room with pillars, so the field has corners, ridges and flat parts.
mapping::OccupancyGrid PillarRoom() {
  mapping::OccupancyGrid grid(120, 90, kResolution, Pose2(-1.0, 0.5, 0.0));
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const bool wall = r == 2 || r == grid.height() - 3 || c == 2 || c == grid.width() - 3;
      const bool pillar = (c / 10) % 3 == 1 && (r / 10) % 3 == 1 && c % 10 < 3 && r % 10 < 3;
      grid.set(c, r, wall || pillar ? mapping::kOccupied : mapping::kFree);
    }
  }
  return grid;
}

class CeresGrid {
 public:
  enum { DATA_DIMENSION = 1 };
  explicit CeresGrid(const ClosenessSurface& s) : surface_(s) {}
  void GetValue(int row, int col, double* value) const { *value = surface_.CellValue(col, row); }

 private:
  const ClosenessSurface& surface_;
};

TEST(ClosenessSurface, IsCeresBicubicInterpolantWithItsDerivatives) {
  const mapping::OccupancyGrid grid = PillarRoom();
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ClosenessSurface surface(&field, kSigma, kPeak);
  const CeresGrid ceres_grid(surface);
  const ceres::BiCubicInterpolator<CeresGrid> interpolator(ceres_grid);
  std::mt19937_64 rng(3);
  // Includes points off the map's edges (value 1 there).
  std::uniform_real_distribution<double> x(-0.2, 120 * kResolution + 0.2), y(-0.2, 90 * kResolution + 0.2);
  double worst_value = 0.0, worst_gradient = 0.0, worst_hessian = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double px = x(rng), py = y(rng);
    const SurfaceSample s = surface.Sample(px, py);
    double f = 0.0, dfdr = 0.0, dfdc = 0.0;
    interpolator.Evaluate(py / kResolution - 0.5, px / kResolution - 0.5, &f, &dfdr, &dfdc);
    worst_value = std::max({worst_value, std::abs(s.value - f), std::abs(surface.Value(px, py) - f)});
    worst_gradient = std::max({worst_gradient, std::abs(s.gradient.x() - dfdc / kResolution),
                               std::abs(s.gradient.y() - dfdr / kResolution)});
    // The Hessian against central differences of the gradient, inside a cell.
    const double step = 1e-6;
    const double cx = std::fmod(px / kResolution - 0.5 + 10.0, 1.0),
                 cy = std::fmod(py / kResolution - 0.5 + 10.0, 1.0);
    if (std::min({cx, cy, 1.0 - cx, 1.0 - cy}) < 1e-3) continue;
    const Eigen::Vector2d gx =
        (surface.Sample(px + step, py).gradient - surface.Sample(px - step, py).gradient) / (2 * step);
    const Eigen::Vector2d gy =
        (surface.Sample(px, py + step).gradient - surface.Sample(px, py - step).gradient) / (2 * step);
    Eigen::Matrix2d numeric;
    numeric.col(0) = gx;
    numeric.col(1) = gy;
    const double scale = std::max(1.0, s.hessian.norm());
    worst_hessian = std::max(worst_hessian, (numeric - s.hessian).norm() / scale);
  }
  std::printf("worst |value| %.2g, |gradient| %.2g /m, relative |hessian| %.2g\n", worst_value,
              worst_gradient, worst_hessian);
  EXPECT_LT(worst_value, kSameInterpolant);
  EXPECT_LT(worst_gradient, kSameInterpolant / kResolution);
  EXPECT_LT(worst_hessian, kDifferenceTolerance);
}

// End points of 360 beams from a pose onto the pillar room's obstacles.
ScanBeams CastBeams(const mapping::OccupancyGrid& grid, const Pose2& map_from_base) {
  ScanBeams beams;
  for (int i = 0; i < 360; i += 2) {
    const double bearing = -kPi + kPi * (i + 0.5) / 180.0;
    const Eigen::Vector2d direction(std::cos(map_from_base.yaw + bearing),
                                    std::sin(map_from_base.yaw + bearing));
    for (double range = 0.05; range < 8.0; range += 0.002) {
      const Eigen::Vector2i cell = grid.CellOf(map_from_base.translation() + range * direction);
      if (!grid.InBounds(cell.x(), cell.y())) break;
      if (grid.IsOccupied(cell.x(), cell.y())) {
        beams.end_in_base.push_back(Eigen::Vector2f(static_cast<float>(range * std::cos(bearing)),
                                                    static_cast<float>(range * std::sin(bearing))));
        break;
      }
    }
  }
  return beams;
}

TEST(ScanRefiner, NewtonConvergesInAFewPasses) {
  const mapping::OccupancyGrid grid = PillarRoom();
  const DistanceField field = DistanceField::Build(grid, 2.0);
  const ScanRefiner refiner(&field, ScanRefinerOptions());
  const Pose2 truth(2.2, 2.3, 0.4);
  const ScanBeams beams = CastBeams(grid, truth);
  ASSERT_GT(beams.end_in_base.size(), 150u);
  // The optimum of the cell-quantized field, from the truth itself.
  const RefineSummary at_truth = refiner.Refine(beams, truth);
  ASSERT_EQ(at_truth.status, RefineStatus::kOk);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> xy(0.0, 0.03), yaw(0.0, 0.02);
  int worst_evaluations = 0;
  double worst_m = 0.0, worst_rad = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 start(truth.x + xy(rng), truth.y + xy(rng), truth.yaw + yaw(rng));
    const RefineSummary r = refiner.Refine(beams, start);
    ASSERT_EQ(r.status, RefineStatus::kOk) << "trial " << trial;
    const Pose2 d = at_truth.map_from_base.inverse() * r.map_from_base;
    worst_m = std::max(worst_m, std::hypot(d.x, d.y));
    worst_rad = std::max(worst_rad, std::abs(d.yaw));
    worst_evaluations = std::max(worst_evaluations, r.evaluations);
  }
  std::printf("from 3 cm / 1.1 deg: worst %.2g m, %.2g rad from the optimum, at most %d passes\n", worst_m,
              worst_rad, worst_evaluations);
  EXPECT_LT(worst_m, 1e-4);
  EXPECT_LT(worst_rad, 1e-4);
  EXPECT_LE(worst_evaluations, 10);
}

}  // namespace
}  // namespace twintag::localization
