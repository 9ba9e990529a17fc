// The odometry error must follow the configured model: random-walk variance
// proportional to distance and rotation, plus the systematic biases, at any
// integration rate.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "twintag/sim/odometry_model.h"

namespace twintag::sim {
namespace {

constexpr int kTrials = 4000;
constexpr double kStdRelTol = 0.06;  // ~3 sigma of a std estimate from 4000 samples.
constexpr double kMeanAbsTol = 0.002;

struct Moments {
  double mean = 0.0;
  double std = 0.0;
};

template <typename F>
Moments Measure(F&& sample) {
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kTrials; ++i) {
    const double v = sample();
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / kTrials;
  return {mean, std::sqrt(sum_sq / kTrials - mean * mean)};
}

// Integrates `steps` equal true increments summing to `total`.
Pose2 Integrate(const OdometryModel& model, const Pose2& total, int steps, std::mt19937_64& rng) {
  const Pose2 increment(total.x / steps, total.y / steps, total.yaw / steps);
  Pose2 odom;
  for (int i = 0; i < steps; ++i) odom = odom * model.Corrupt(increment, rng);
  return odom;
}

class OdometryNoiseTest : public ::testing::TestWithParam<int> {};

TEST_P(OdometryNoiseTest, StraightMetreMatchesTheModel) {
  OdometryNoise noise;
  noise.trans_per_sqrt_m = 0.02;
  noise.rot_per_sqrt_m = 0.01;
  noise.scale_bias = 0.01;
  noise.yaw_bias_per_m = 0.0;
  const OdometryModel model(noise, DriveType::kDiff);
  std::mt19937_64 rng(11);
  const int steps = GetParam();
  std::vector<Pose2> ends;
  for (int i = 0; i < kTrials; ++i) ends.push_back(Integrate(model, Pose2(1.0, 0.0, 0.0), steps, rng));
  size_t k = 0;
  const Moments yaw = Measure([&] { return ends[k++].yaw; });
  EXPECT_NEAR(yaw.mean, 0.0, kMeanAbsTol);
  EXPECT_NEAR(yaw.std, noise.rot_per_sqrt_m, kStdRelTol * noise.rot_per_sqrt_m);
  // Distance along the path: scale bias plus the translation random walk.
  k = 0;
  const Moments along = Measure([&] { return ends[k++].x - 1.0; });
  EXPECT_NEAR(along.mean, noise.scale_bias, kMeanAbsTol);
  // Heading noise adds a little along-track spread, (1 - cos) is second order.
  EXPECT_NEAR(along.std, noise.trans_per_sqrt_m, kStdRelTol * noise.trans_per_sqrt_m);
}

TEST_P(OdometryNoiseTest, TurnInPlaceMatchesTheModel) {
  OdometryNoise noise;
  noise.rot_per_sqrt_rad = 0.02;
  noise.trans_per_sqrt_rad = 0.005;
  noise.scale_bias = 0.0;
  const OdometryModel model(noise, DriveType::kOmni);
  std::mt19937_64 rng(12);
  const int steps = GetParam();
  const Moments yaw = Measure([&] { return Integrate(model, Pose2(0.0, 0.0, 1.0), steps, rng).yaw - 1.0; });
  EXPECT_NEAR(yaw.mean, 0.0, kMeanAbsTol);
  EXPECT_NEAR(yaw.std, noise.rot_per_sqrt_rad, kStdRelTol * noise.rot_per_sqrt_rad);
}

INSTANTIATE_TEST_SUITE_P(IntegrationSteps, OdometryNoiseTest, ::testing::Values(10, 100));

TEST(OdometryNoise, YawBiasAccumulatesPerMetre) {
  OdometryNoise noise;
  noise.rot_per_sqrt_m = 0.0;
  noise.rot_per_sqrt_rad = 0.0;
  noise.yaw_bias_per_m = 0.003;
  const OdometryModel model(noise, DriveType::kDiff);
  std::mt19937_64 rng(13);
  EXPECT_NEAR(Integrate(model, Pose2(2.0, 0.0, 0.0), 50, rng).yaw, 0.006, 1e-12);
}

TEST(OdometryNoise, TeleportsAreInvisibleToOdometry) {
  TruthTrajectory truth;
  truth.dt_s = 0.1;
  for (int i = 0; i < 20; ++i) {
    TruthSample s;
    s.t = i * truth.dt_s;
    s.map_from_base = i < 10 ? Pose2(0.0, 0.0, 0.0) : Pose2(5.0, 5.0, 1.0);
    s.teleported = i == 10;
    truth.samples.push_back(s);
  }
  OdometrySim spec;
  spec.rate_hz = 10.0;
  std::mt19937_64 rng(14);
  const auto odometry = SimulateOdometry(truth, spec, DriveType::kDiff, rng);
  for (const OdomSample& s : odometry) EXPECT_EQ(s.odom_from_base.x, 0.0);
}

}  // namespace
}  // namespace twintag::sim
