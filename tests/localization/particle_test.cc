#include "twintag/localization/particle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "twintag/common/angles.h"
#include "twintag/localization/motion_model.h"

namespace twintag::localization {
namespace {

TEST(Kld, CountGrowsWithBinsAndMatchesTheFormula) {
  EXPECT_EQ(KldSampleCount(1, 0.05, 0.99), 1);
  int previous = 1;
  for (int k = 2; k < 2000; k *= 2) {
    const int n = KldSampleCount(k, 0.05, 0.99);
    EXPECT_GT(n, previous);
    previous = n;
  }
  // Fox 2003 eq. 11 by hand for k = 10, err 0.05, z 0.99.
  const double b = 2.0 / (9.0 * 9.0);
  const double x = 1.0 - b + std::sqrt(b) * 0.99;
  EXPECT_EQ(KldSampleCount(10, 0.05, 0.99), static_cast<int>(std::ceil(9.0 / 0.1 * x * x * x)));
  EXPECT_GT(KldSampleCount(10, 0.01, 0.99), KldSampleCount(10, 0.05, 0.99));
}

TEST(Bins, YawWrapsAtPi) {
  const BinSize bins;
  // Yaw pi and -pi are the same heading: the same bin.
  EXPECT_EQ(BinKey(Pose2(0.1, 0.1, kPi), bins), BinKey(Pose2(0.1, 0.1, -kPi), bins));
  // A cloud straddling +-pi is one cluster, with its mean at pi.
  std::vector<Particle> cloud;
  for (int i = -10; i <= 10; ++i)
    cloud.push_back({Pose2(1.0, 1.0, NormalizeAngle(kPi + 0.01 * i)), 1.0 / 21});
  const std::vector<Cluster> clusters = FindClusters(cloud, bins);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_NEAR(std::abs(clusters[0].spread.mean.yaw), kPi, 1e-9);
  EXPECT_LT(clusters[0].spread.var_yaw, 1e-2);
}

TEST(Clusters, SeparateCloudsAreSeparateClustersHeaviestFirst) {
  std::vector<Particle> cloud;
  for (int i = 0; i < 30; ++i) cloud.push_back({Pose2(0.0 + 0.01 * i, 0.0, 0.0), 0.02});
  for (int i = 0; i < 20; ++i) cloud.push_back({Pose2(5.0 + 0.01 * i, 5.0, 1.0), 0.02});
  const std::vector<Cluster> clusters = FindClusters(cloud, BinSize());
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].weight, 0.6, 1e-12);
  EXPECT_NEAR(clusters[0].spread.mean.x, 0.145, 1e-9);
  EXPECT_EQ(clusters[1].count, 20);
}

// Systematic resampling is unbiased: each particle is drawn floor or ceil of
// N w_i times, and N w_i times on average over the offset.
TEST(SystematicResample, IsUnbiased) {
  std::mt19937_64 rng(5);
  std::vector<Particle> particles(50);
  double sum = 0.0;
  for (Particle& p : particles) sum += (p.weight = std::exponential_distribution<double>(1.0)(rng));
  for (Particle& p : particles) p.weight /= sum;
  constexpr int kCount = 173;
  std::vector<double> mean_count(particles.size(), 0.0);
  constexpr int kOffsets = 2000;
  for (int t = 0; t < kOffsets; ++t) {
    std::vector<int> count(particles.size(), 0);
    for (size_t i : SystematicResample(particles, kCount, (t + 0.5) / kOffsets)) ++count[i];
    for (size_t i = 0; i < particles.size(); ++i) {
      const double expected = kCount * particles[i].weight;
      ASSERT_GE(count[i], std::floor(expected) - 1e-9);
      ASSERT_LE(count[i], std::ceil(expected) + 1e-9);
      mean_count[i] += static_cast<double>(count[i]) / kOffsets;
    }
  }
  constexpr double kMeanTolerance = 1e-3;  // Offsets on a regular grid of 2000.
  for (size_t i = 0; i < particles.size(); ++i) {
    EXPECT_NEAR(mean_count[i], kCount * particles[i].weight, kMeanTolerance);
  }
}

// Moments of the motion models against their definitions.
TEST(MotionModel, DiffDriveMomentsMatchTheNoiseModel) {
  MotionNoise noise{0.1, 0.05, 0.2, 0.02, 0.0};
  const DiffDriveMotionModel model(noise);
  const Pose2 before(1.0, 2.0, 0.3);
  const Pose2 after = before * Pose2(0.5, 0.0, 0.0);  // Straight 0.5 m.
  std::vector<Particle> particles(40000, Particle{Pose2(0.0, 0.0, 0.0), 1.0});
  std::mt19937_64 rng(9);
  model.Sample(before, after, &particles, &rng);
  double mean_x = 0, mean_yaw = 0, var_x = 0, var_yaw = 0;
  for (const Particle& p : particles) mean_x += p.map_from_base.x, mean_yaw += p.map_from_base.yaw;
  mean_x /= particles.size();
  mean_yaw /= particles.size();
  for (const Particle& p : particles) {
    var_x += std::pow(p.map_from_base.x - mean_x, 2);
    var_yaw += std::pow(p.map_from_base.yaw - mean_yaw, 2);
  }
  var_x /= particles.size();
  var_yaw /= particles.size();
  constexpr double kRelative = 0.05;  // 40000 samples: about 1.5% standard error on a variance.
  EXPECT_NEAR(mean_x, 0.5, 0.005);
  EXPECT_NEAR(mean_yaw, 0.0, 0.005);
  EXPECT_NEAR(var_x, noise.alpha3 * 0.25, kRelative * noise.alpha3 * 0.25);
  // Two rotations, each with variance alpha2 * trans^2.
  EXPECT_NEAR(var_yaw, 2.0 * noise.alpha2 * 0.25, kRelative * 2.0 * noise.alpha2 * 0.25);
}

TEST(MotionModel, OmniStrafeAndZeroMotion) {
  MotionNoise noise{0.0, 0.0, 0.0, 0.0, 0.3};
  const OmniMotionModel model(noise);
  std::vector<Particle> particles(20000, Particle{Pose2(0.0, 0.0, kPi / 2), 1.0});
  std::mt19937_64 rng(4);
  // Odometry moves sideways (to the left) by 0.4 m; particles face +y, so they move to -x.
  model.Sample(Pose2(0, 0, 0), Pose2(0, 0.4, 0), &particles, &rng);
  double mean_x = 0, mean_y = 0, var_x = 0;
  for (const Particle& p : particles) mean_x += p.map_from_base.x, mean_y += p.map_from_base.y;
  mean_x /= particles.size();
  mean_y /= particles.size();
  for (const Particle& p : particles) var_x += std::pow(p.map_from_base.y - mean_y, 2);
  var_x /= particles.size();
  EXPECT_NEAR(mean_x, -0.4, 0.005);
  EXPECT_NEAR(mean_y, 0.0, 0.005);
  // Strafe is across the travel direction: along y for these particles.
  EXPECT_NEAR(var_x, 0.3 * 0.16, 0.05 * 0.3 * 0.16);
  // No motion, no noise.
  std::vector<Particle> still(10, Particle{Pose2(1, 1, 1), 1.0});
  DiffDriveMotionModel(MotionNoise{}).Sample(Pose2(2, 2, 2), Pose2(2, 2, 2), &still, &rng);
  EXPECT_DOUBLE_EQ(still[3].map_from_base.x, 1.0);
  EXPECT_DOUBLE_EQ(still[3].map_from_base.yaw, 1.0);
}

}  // namespace
}  // namespace twintag::localization
