// The odometry's distance scale learnt from scans that fixed their motion.

#include "twintag/mapping/odometry_scale.h"

#include <gtest/gtest.h>

#include <random>

namespace twintag::mapping {
namespace {

constexpr double kScaleTolerance = 0.002;
constexpr double kStepM = 0.05;  // 0.6 m/s at 12.5 Hz.

// A straight drive of `steps` scans; the odometry reports (1 + bias) of each
// true step plus noise of `noise_m` per step (the estimator must not be
// biased by it); every scan fixed its motion unless fixed(i) says not.
template <typename Fixed>
void Drive(OdometryScale* scale, int steps, double bias, double noise_m, std::mt19937_64* rng, Fixed fixed,
           Pose2* pose) {
  std::normal_distribution<double> noise(0.0, noise_m);
  for (int i = 0; i < steps; ++i) {
    const Pose2 truth_step(kStepM, 0.0, 0.002);
    *pose = *pose * truth_step;
    const Pose2 odom((1.0 + bias) * kStepM + noise(*rng), 0.0, 0.002);
    scale->AddScan(odom, *pose, fixed(i));
  }
}

TEST(OdometryScale, LearnsAWheelRadiusOnePercentOffDespiteNoisySteps) {
  const OdometryScaleOptions options;
  OdometryScale scale(options);
  std::mt19937_64 rng(7);
  Pose2 pose;
  // Per step the noise is a tenth of the step: a per-step ratio would come
  // out about 1% low.
  Drive(
      &scale, 2000, 0.01, 0.005, &rng, [](int) { return true; }, &pose);
  EXPECT_NEAR(scale.scale(), 1.0 / 1.01, kScaleTolerance);
  EXPECT_GT(scale.calibrated_travel_m(), 90.0);
}

TEST(OdometryScale, OneUntilEnoughTravelAndWhenDisabled) {
  OdometryScaleOptions options;
  OdometryScale scale(options);
  std::mt19937_64 rng(1);
  Pose2 pose;
  Drive(
      &scale, 60, 0.05, 0.0, &rng, [](int) { return true; }, &pose);  // 3 m.
  EXPECT_EQ(scale.scale(), 1.0);
  Drive(
      &scale, 60, 0.05, 0.0, &rng, [](int) { return true; }, &pose);
  EXPECT_NEAR(scale.scale(), 1.0 / 1.05, kScaleTolerance);
  options.enabled = false;
  OdometryScale off(options);
  Drive(
      &off, 200, 0.05, 0.0, &rng, [](int) { return true; }, &pose);
  EXPECT_EQ(off.scale(), 1.0);
  EXPECT_EQ(off.Correct(Pose2(1.0, 0.5, 0.1)).x, 1.0);
}

// Scans that did not fix their motion (a corridor's axis held at the
// odometry) are no evidence: with the odometry 5% long through them, the
// scale is learnt from the others only.
TEST(OdometryScale, ScansThatDidNotFixTheirMotionAreLeftOut) {
  OdometryScale scale{OdometryScaleOptions()};
  std::mt19937_64 rng(3);
  Pose2 pose;
  for (int lap = 0; lap < 10; ++lap) {
    Drive(
        &scale, 40, 0.02, 0.0, &rng, [](int) { return true; }, &pose);
    // Held: the matched pose is the prediction, as long as the odometry says.
    for (int i = 0; i < 40; ++i) {
      const Pose2 odom(1.05 * kStepM, 0.0, 0.0);
      pose = pose * odom;
      scale.AddScan(odom, pose, false);
    }
  }
  EXPECT_NEAR(scale.scale(), 1.0 / 1.02, kScaleTolerance);
}

// Stale odometry (repeated readings, then a jump, as on MIT CSAIL) makes
// segments scans and odometry disagree on: left out.
TEST(OdometryScale, StaleOdometrySegmentsAreLeftOut) {
  OdometryScale scale{OdometryScaleOptions()};
  Pose2 pose;
  for (int i = 0; i < 4000; ++i) {
    const Pose2 truth_step(kStepM, 0.0, 0.0);
    pose = pose * truth_step;
    // Every 100 steps the odometry stalls for 30 and then jumps by them.
    const int phase = i % 100;
    const double reported = phase < 30 ? 0.0 : phase == 30 ? 31 * kStepM : kStepM;
    scale.AddScan(Pose2(reported, 0.0, 0.0), pose, true);
  }
  EXPECT_NEAR(scale.scale(), 1.0, kScaleTolerance);
}

TEST(OdometryScale, ACorrectionIsClampedAndOptionsChecked) {
  OdometryScaleOptions options;
  options.max_correction = 0.02;
  OdometryScale scale(options);
  std::mt19937_64 rng(5);
  Pose2 pose;
  Drive(
      &scale, 400, 0.10, 0.0, &rng, [](int) { return true; }, &pose);
  EXPECT_NEAR(scale.scale(), 0.98, 1e-12);
  EXPECT_NEAR(scale.Correct(Pose2(1.0, -0.5, 0.3)).y, -0.49, 1e-12);
  EXPECT_EQ(scale.Correct(Pose2(1.0, -0.5, 0.3)).yaw, 0.3);
  EXPECT_EQ(options.Check(), "");
  options.memory_m = 0.0;
  EXPECT_NE(options.Check(), "");
  options = OdometryScaleOptions();
  options.max_segment_mismatch = 1.5;
  EXPECT_NE(options.Check(), "");
}

// The noise about the scale, from the same segments: a drive whose odometry
// random-walks as the simulator's does (variances linear in the motion),
// 1% long, turning now and then. Each standard deviation comes back within
// kNoiseTolerance of what the odometry was given.
TEST(OdometryScale, LearnsTheOdometrysNoiseAboutTheScale) {
  constexpr double kAlong = 0.02, kLateral = 0.01, kYawPerM = 0.005, kYawPerRad = 0.02;
  constexpr double kNoiseTolerance = 0.2;  // Relative, over ~400 segments.
  OdometryScale scale{OdometryScaleOptions()};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  Pose2 pose;
  for (int i = 0; i < 8000; ++i) {
    const double turn = (i / 100) % 3 == 0 ? 0.02 : 0.0;  // Every third metre-ish a bend.
    const Pose2 truth_step(kStepM, 0.0, turn);
    pose = pose * truth_step;
    const Pose2 odom(
        1.01 * kStepM + kAlong * std::sqrt(kStepM) * unit(rng), kLateral * std::sqrt(kStepM) * unit(rng),
        turn + std::sqrt(kYawPerM * kYawPerM * kStepM + kYawPerRad * kYawPerRad * turn) * unit(rng));
    scale.AddScan(odom, pose, true);
  }
  const OdometryNoise noise = scale.noise();
  ASSERT_TRUE(noise.known());
  EXPECT_GT(noise.segments, 300);
  EXPECT_NEAR(noise.along_per_sqrt_m, kAlong, kNoiseTolerance * kAlong);
  // Sideways also holds the heading's random walk over each segment (3 mm
  // over 1 m), a few per cent of the given.
  EXPECT_NEAR(noise.lateral_per_sqrt_m, kLateral, kNoiseTolerance * kLateral);
  EXPECT_NEAR(noise.yaw_per_sqrt_m, kYawPerM, kNoiseTolerance * kYawPerM);
  EXPECT_NEAR(noise.yaw_per_sqrt_rad, kYawPerRad, kNoiseTolerance * kYawPerRad);
}

TEST(OdometryScale, NoiseUnknownOnTooFewSegments) {
  OdometryScale scale{OdometryScaleOptions()};
  Pose2 pose;
  for (int i = 0; i < 20 * (OdometryScale::kMinNoiseSegments - 1); ++i) {
    pose = pose * Pose2(kStepM, 0.0, 0.0);
    scale.AddScan(Pose2(kStepM, 0.0, 0.0), pose, true);
  }
  EXPECT_FALSE(scale.noise().known());
}

}  // namespace
}  // namespace twintag::mapping
