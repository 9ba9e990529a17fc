#include "twintag/evaluation/scan_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "twintag/common/errors.h"
#include "twintag/evaluation/relation_scan_check.h"

namespace twintag::evaluation {
namespace {

// An 8 x 6 m room with a 1 x 0.5 m box in it: every direction constrained.
constexpr double kRoomHalfX = 4.0, kRoomHalfY = 3.0;
constexpr double kBoxMinX = 1.0, kBoxMaxX = 2.0, kBoxMinY = -2.0, kBoxMaxY = -1.5;
constexpr double kExactM = 1e-6;  // A flat wall's lines are exact.
constexpr double kFitToleranceM = 1e-3;

// Distance along the ray to the nearest wall or box face.
double CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction) {
  double best = std::numeric_limits<double>::infinity();
  const auto hit_x = [&](double x, double y_min, double y_max) {
    if (std::abs(direction.x()) < 1e-12) return;
    const double t = (x - origin.x()) / direction.x();
    const double y = origin.y() + t * direction.y();
    if (t > 1e-9 && y >= y_min && y <= y_max) best = std::min(best, t);
  };
  const auto hit_y = [&](double y, double x_min, double x_max) {
    if (std::abs(direction.y()) < 1e-12) return;
    const double t = (y - origin.y()) / direction.y();
    const double x = origin.x() + t * direction.x();
    if (t > 1e-9 && x >= x_min && x <= x_max) best = std::min(best, t);
  };
  hit_x(-kRoomHalfX, -kRoomHalfY, kRoomHalfY);
  hit_x(kRoomHalfX, -kRoomHalfY, kRoomHalfY);
  hit_y(-kRoomHalfY, -kRoomHalfX, kRoomHalfX);
  hit_y(kRoomHalfY, -kRoomHalfX, kRoomHalfX);
  hit_x(kBoxMinX, kBoxMinY, kBoxMaxY);
  hit_x(kBoxMaxX, kBoxMinY, kBoxMaxY);
  hit_y(kBoxMinY, kBoxMinX, kBoxMaxX);
  hit_y(kBoxMaxY, kBoxMinX, kBoxMaxX);
  return best;
}

LaserSpec Laser() {
  LaserSpec laser;
  laser.angle_min_rad = -M_PI;
  laser.angle_increment_rad = M_PI / 180.0;
  laser.beams = 360;
  laser.range_min_m = 0.1;
  laser.range_max_m = 30.0;
  return laser;
}

Scan ScanFrom(const Pose2& room_from_base, const LaserSpec& laser, double t) {
  Scan scan;
  scan.t = t;
  for (int i = 0; i < laser.beams; ++i) {
    const double bearing = room_from_base.yaw + laser.BearingOf(i);
    scan.ranges_m.push_back(static_cast<float>(
        CastRay(room_from_base.translation(), Eigen::Vector2d(std::cos(bearing), std::sin(bearing)))));
  }
  return scan;
}

const Pose2 kRoomFromA(-1.0, 0.5, 0.1);
const Pose2 kRoomFromB(-0.6, 0.4, 0.3);

TEST(ScanAlignment, TheTrueRelationLaysOneScanOnTheOtherAndAnOffsetOneDoesNot) {
  const LaserSpec laser = Laser();
  const ScanAlignmentOptions options;
  const AlignmentTarget a(ScanPointsInBase(ScanFrom(kRoomFromA, laser, 0.0), laser, options), options);
  const ScanPoints b = ScanPointsInBase(ScanFrom(kRoomFromB, laser, 0.1), laser, options);
  const Pose2 a_from_b = kRoomFromA.inverse() * kRoomFromB;
  const ScanAlignment exact = a.Residual(b, a_from_b);
  ASSERT_TRUE(exact.Valid(options));
  EXPECT_LT(exact.trimmed_mean_m, kExactM);

  const ScanAlignment off = a.Residual(b, a_from_b * Pose2(0.02, 0.0, 0.0));
  ASSERT_TRUE(off.Valid(options));
  EXPECT_GT(off.trimmed_mean_m, 0.008);  // Measured 0.0096: the walls across the 2 cm, after the trim.

  const Pose2 fitted = a.Fit(b, a_from_b * Pose2(0.05, -0.04, 0.03));
  EXPECT_NEAR(fitted.x, a_from_b.x, kFitToleranceM);
  EXPECT_NEAR(fitted.y, a_from_b.y, kFitToleranceM);
  EXPECT_NEAR(fitted.yaw, a_from_b.yaw, kFitToleranceM);
}

Dataset TwoScanDataset() {
  Dataset dataset;
  dataset.info.laser = Laser();
  dataset.scans = {ScanFrom(kRoomFromA, dataset.info.laser, 10.0),
                   ScanFrom(kRoomFromB, dataset.info.laser, 10.2),
                   ScanFrom(Pose2(2.5, 2.0, 2.0), dataset.info.laser, 30.0)};
  return dataset;
}

TEST(RelationScanCheck, AReferenceOffTheScansIsCaughtAndTheScansFitRecoversTheTruth) {
  const Dataset dataset = TwoScanDataset();
  const std::vector<TimedPose2> truth{{10.0, kRoomFromA}, {10.2, kRoomFromB}, {30.0, {2.5, 2.0, 2.0}}};
  Relation off;  // A reference 3 cm off the truth, as a benchmark's can be.
  off.t1 = 10.0;
  off.t2 = 10.2;
  off.t1_from_t2 = kRoomFromA.inverse() * kRoomFromB * Pose2(0.03, 0.0, 0.0);
  Relation far = off;  // 20 s apart: not checked.
  far.t2 = 30.0;
  const RelationScanCheckResult r = CheckRelationsAgainstScans(dataset, truth, {off, far}, {});
  EXPECT_EQ(r.checked, 1);
  EXPECT_EQ(r.beyond_gap, 1);
  EXPECT_EQ(r.trajectory_fits_better, 1);
  EXPECT_LT(r.trajectory_residual_mean_m, kExactM);
  EXPECT_GT(r.reference_residual_mean_m, 0.005);
  EXPECT_NEAR(r.trajectory_error_mean_m, 0.03, kFitToleranceM);
  EXPECT_NEAR(r.fitted_error_mean_m, 0.03, kFitToleranceM);  // The scans say what the trajectory says.
  EXPECT_EQ(r.reference_is_odometry, -1);                    // No scan odometry in the dataset.
}

TEST(RelationScanCheck, NothingToCheckIsAnErrorNamingTheTrajectory) {
  const Dataset dataset = TwoScanDataset();
  const std::vector<TimedPose2> truth{{10.0, kRoomFromA}};
  Relation r;
  r.t1 = 10.0;
  r.t2 = 10.2;  // No pose at 10.2.
  try {
    CheckRelationsAgainstScans(dataset, truth, {r}, {}, "poses.tum");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses.tum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 without a scan or pose"), std::string::npos) << e.what();
  }
  RelationScanCheckOptions bad;
  bad.alignment.trim_fraction = 0.0;
  EXPECT_NE(bad.Check().find("trim_fraction"), std::string::npos);
}

}  // namespace
}  // namespace twintag::evaluation
