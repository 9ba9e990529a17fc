// The carried estimate's uncertainty against Monte Carlo: many poses driven
// by an odometry with the model's random walks and a scale error of the
// given variance, their spread compared with what Carry predicts.

#include "twintag/localization/odometry_error_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace twintag::localization {
namespace {

constexpr double kStepM = 0.08;
// Monte Carlo over kSamples: a variance's own relative error is sqrt(2 / N).
constexpr int kSamples = 4000;
constexpr double kVarianceTolerance = 0.1;

struct Drive {
  int steps;
  double turn_per_step;
};

void ExpectCarryMatchesMonteCarlo(const OdometryErrorParams& params, double scale_sigma, const Drive& drive) {
  const OdometryErrorModel model(params);
  const double scale = 0.99;
  // The model's prediction, from a start known exactly.
  Pose2 predicted(1.0, 2.0, 0.3);
  CarriedUncertainty carried;
  for (int i = 0; i < drive.steps; ++i) {
    model.Carry(Pose2(scale * kStepM, 0.0, drive.turn_per_step), scale, scale_sigma * scale_sigma, &predicted,
                &carried);
  }
  // The truth: each sample's true scale is off by one draw, its steps by the walks.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kSamples; ++k) {
    const double scale_error = scale_sigma * unit(rng);
    Pose2 pose(1.0, 2.0, 0.3);
    for (int i = 0; i < drive.steps; ++i) {
      const double turn = std::abs(drive.turn_per_step);
      const Pose2 step(
          (scale + scale_error) / scale * scale * kStepM +
              params.along_per_sqrt_m * std::sqrt(kStepM) * unit(rng),
          params.lateral_per_sqrt_m * std::sqrt(kStepM) * unit(rng),
          drive.turn_per_step + std::sqrt(params.yaw_per_sqrt_m * params.yaw_per_sqrt_m * kStepM +
                                          params.yaw_per_sqrt_rad * params.yaw_per_sqrt_rad * turn) *
                                    unit(rng));
      pose = pose * step;
    }
    const Eigen::Vector3d d(pose.x - predicted.x, pose.y - predicted.y,
                            NormalizeAngle(pose.yaw - predicted.yaw));
    second += d * d.transpose();
  }
  second /= kSamples;
  for (int r = 0; r < 3; ++r) {
    const double predicted_variance = carried.covariance(r, r);
    EXPECT_NEAR(second(r, r), predicted_variance, kVarianceTolerance * predicted_variance + 1e-12)
        << "row " << r;
  }
  // The x-y correlation too (the drive's direction sets it).
  const double rho_mc = second(0, 1) / std::sqrt(second(0, 0) * second(1, 1));
  const double rho =
      carried.covariance(0, 1) / std::sqrt(carried.covariance(0, 0) * carried.covariance(1, 1));
  EXPECT_NEAR(rho_mc, rho, 0.05);
}

// 20 m straight: the along error is the scale's (linear in the distance)
// plus the walk's (its square root); sideways the heading's walk swings the
// path (first order: small angles).
TEST(OdometryErrorModel, StraightDriveMatchesMonteCarlo) {
  ExpectCarryMatchesMonteCarlo({0.02, 0.003, 0.005, 0.01}, 0.005, {250, 0.0});
}

// A 90-degree arc: the along and sideways errors rotate with the path.
TEST(OdometryErrorModel, ArcMatchesMonteCarlo) {
  ExpectCarryMatchesMonteCarlo({0.02, 0.003, 0.005, 0.02}, 0.005, {200, M_PI / 2 / 200});
}

// Without a scale error and a heading walk the along variance is the walk's
// alone: exactly along^2 times the distance.
TEST(OdometryErrorModel, WalkAloneGrowsLinearly) {
  const OdometryErrorModel model({0.02, 0.0, 0.0, 0.0});
  Pose2 pose;
  CarriedUncertainty carried;
  for (int i = 0; i < 100; ++i) model.Carry(Pose2(0.1, 0.0, 0.0), 1.0, 0.0, &pose, &carried);
  EXPECT_NEAR(pose.x, 10.0, 1e-9);
  EXPECT_NEAR(carried.covariance(0, 0), 0.02 * 0.02 * 10.0, 1e-12);
  EXPECT_NEAR(carried.covariance(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(carried.with_scale.norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace twintag::localization
