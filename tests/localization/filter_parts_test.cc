// The localizer's parts on their own, in the tiny room (tests/testing/fixtures.h):
// the sensor models, the particle filter, the learnt odometry and the
// carried estimate. Bounds sit
// about 1.5x what these runs measure (printed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "testing/fixtures.h"
#include "twintag/localization/carried_estimate.h"
#include "twintag/localization/learnt_odometry.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/particle_filter.h"
#include "twintag/localization/sensor_model.h"

namespace twintag::localization {
namespace {

constexpr uint64_t kSeed = 17;
const Pose2 kTruth(2.0, 4.5, 0.4);  // Free floor, boxes and walls in view.

struct Room {
  mapping::OccupancyGrid grid = twintag::testing::TinyRoom();
  LaserSpec laser = twintag::testing::TinyLaser();
  DistanceField field = DistanceField::Build(grid, AmclParams().sensor.laser_likelihood_max_dist);
  ScanBeams Beams(const Pose2& at, int max_beams = 60, std::mt19937_64* rng = nullptr) const {
    const Scan scan = twintag::testing::SynthesizeScan(grid, laser, at, 0.0, rng ? 0.01 : 0.0, rng);
    return SelectBeams(scan, laser, {max_beams, laser.range_min_m, laser.range_max_m});
  }
};

// Both sensor models score the true pose above every pose 10 cm or 0.1 rad
// off it, and Weigh multiplies each particle's weight by Likelihood.
TEST(SensorModel, TheTruePoseScoresHighestAndWeighAgreesWithLikelihood) {
  const Room room;
  std::mt19937_64 rng(kSeed);
  const ScanBeams beams = room.Beams(kTruth, 60, &rng);
  const SensorModelParams p;
  const LikelihoodFieldModel field_model(&room.field, p.LikelihoodField(), room.laser.range_max_m);
  const BeamModel beam_model(&room.grid, p.Beam());
  const double at_truth_field = field_model.Likelihood(beams, kTruth);
  const double at_truth_beam = beam_model.Likelihood(beams, kTruth);
  for (const Pose2& off : {Pose2(0.1, 0, 0), Pose2(0, 0.1, 0), Pose2(-0.1, 0, 0), Pose2(0, 0, 0.1),
                           Pose2(0, 0, -0.1), Pose2(0.07, 0.07, 0)}) {
    EXPECT_GT(at_truth_field, field_model.Likelihood(beams, kTruth * off)) << off.x << " " << off.y;
    EXPECT_GT(at_truth_beam, beam_model.Likelihood(beams, kTruth * off)) << off.x << " " << off.y;
  }
  std::vector<Particle> particles = {{kTruth, 0.5}, {kTruth * Pose2(0.2, 0, 0), 0.25}};
  const double total = field_model.Weigh(beams, &particles);
  EXPECT_NEAR(particles[0].weight, 0.5 * at_truth_field, 1e-9 * at_truth_field);
  EXPECT_NEAR(total, particles[0].weight + particles[1].weight, 1e-9 * total);
}

// A cast ray stops at the first wall: west to the room's wall (its cells
// from x = 0 to 0.05), east to box a's left face at x = 3.0.
TEST(SensorModel, BeamModelCastsToTheFirstWall) {
  const Room room;
  const BeamModel beam_model(&room.grid, BeamModelParams());
  const double west = beam_model.CastRay({2.0, 2.6}, M_PI, 12.0);
  const double east = beam_model.CastRay({2.0, 2.6}, 0.0, 12.0);
  std::printf("cast rays from (2.0, 2.6): west %.3f m, east %.3f m\n", west, east);
  EXPECT_NEAR(west, 1.95, 0.05);  // Steps of half a cell.
  EXPECT_NEAR(east, 1.0, 0.05);
  EXPECT_NEAR(beam_model.CastRay({2.0, 2.6}, M_PI, 1.0), 1.0, 1e-9);  // Nothing within 1 m.
}

// The Gaussian start draws the covariance it was given.
TEST(ParticleFilter, InitGaussianDrawsItsCovariance) {
  const Room room;
  ParticleFilter filter(AmclParams(), &room.grid, &room.field, room.laser.range_max_m);
  std::mt19937_64 rng(kSeed);
  const Eigen::Matrix3d covariance = Eigen::Vector3d(0.04, 0.01, 0.02).asDiagonal();
  filter.InitGaussian(kTruth, covariance, 2000, &rng);
  const ParticleSpread spread = filter.Spread();
  std::printf("2000 draws: mean off %.4f m, var x %.4f y %.4f yaw %.4f\n",
              std::hypot(spread.mean.x - kTruth.x, spread.mean.y - kTruth.y), spread.var_x, spread.var_y,
              spread.var_yaw);
  EXPECT_EQ(filter.particles().size(), 2000u);
  EXPECT_LT(std::hypot(spread.mean.x - kTruth.x, spread.mean.y - kTruth.y), 0.015);
  EXPECT_NEAR(spread.var_x, 0.04, 0.006);
  EXPECT_NEAR(spread.var_y, 0.01, 0.0015);
  EXPECT_NEAR(spread.var_yaw, 0.02, 0.003);
}

// Started 30 cm and 0.15 rad off, the robot driving 5 cm per scan: the
// scans pull the cloud onto the truth (the motion noise lets it move), and
// KLD sampling shrinks it toward min_particles.
TEST(ParticleFilter, CorrectionsPullAWrongCloudOntoTheTruthAndShrinkIt) {
  const Room room;
  ParticleFilter filter(AmclParams(), &room.grid, &room.field, room.laser.range_max_m);
  std::mt19937_64 rng(kSeed);
  Pose2 truth = kTruth;
  filter.InitGaussian(truth * Pose2(0.3, -0.1, 0.15), Eigen::Vector3d(0.1, 0.1, 0.05).asDiagonal(), 2000,
                      &rng);
  for (int i = 0; i < 20; ++i) {
    const Pose2 step(0.05, 0.0, 0.0);
    filter.Predict(truth, truth * step, &rng);  // Odometry in the map's frame: exact.
    truth = truth * step;
    filter.Correct(room.Beams(truth, 60, &rng), &rng);
  }
  const Cluster best = filter.Clusters().front();
  const double off = std::hypot(best.spread.mean.x - truth.x, best.spread.mean.y - truth.y);
  const double yaw_off = std::abs(NormalizeAngle(best.spread.mean.yaw - truth.yaw));
  std::printf("after 20 corrections: best cluster %.4f m, %.4f rad off; %zu particles\n", off, yaw_off,
              filter.particles().size());
  EXPECT_LT(off,
            0.055);  // Measured 37 mm: the likelihood is flat within a cell (the refinement sharpens it).
  EXPECT_LT(yaw_off, 0.0055);                  // Measured 0.0035 rad.
  EXPECT_EQ(filter.particles().size(), 500u);  // min_particles: measured.
}

// A uniform start puts every particle on a free cell.
TEST(ParticleFilter, InitUniformOnlyOnFreeCells) {
  const Room room;
  ParticleFilter filter(AmclParams(), &room.grid, &room.field, room.laser.range_max_m);
  std::mt19937_64 rng(kSeed);
  filter.InitUniform(3000, &rng);
  ASSERT_EQ(filter.particles().size(), 3000u);
  for (const Particle& p : filter.particles()) {
    const Eigen::Vector2i cell = room.grid.CellOf(p.map_from_base.translation());
    ASSERT_TRUE(room.grid.IsFree(cell.x(), cell.y())) << p.map_from_base.x << " " << p.map_from_base.y;
  }
}

// The motion model moves the cloud by the odometry's increment, in each
// particle's own frame.
TEST(ParticleFilter, PredictMovesTheCloudByTheOdometry) {
  const Room room;
  AmclParams params;
  params.motion.alpha1 = params.motion.alpha2 = params.motion.alpha3 = params.motion.alpha4 = 0.0;
  ParticleFilter filter(params, &room.grid, &room.field, room.laser.range_max_m);
  std::mt19937_64 rng(kSeed);
  filter.InitGaussian(kTruth, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal(), 10, &rng);
  const std::vector<Particle> before = filter.particles();
  filter.Predict(Pose2(1.0, 1.0, 0.0), Pose2(1.0, 1.0, 0.0) * Pose2(0.5, 0.0, 0.2), &rng);
  for (size_t i = 0; i < before.size(); ++i) {
    const Pose2 expected = before[i].map_from_base * Pose2(0.5, 0.0, 0.2);
    EXPECT_TRUE(twintag::testing::PoseNear(filter.particles()[i].map_from_base, expected, 1e-12, 1e-12));
  }
}

// The learnt odometry: scans that fix each step teach it the wheels' scale;
// its scaled odometry then follows the ground.
TEST(LearntOdometry, LearnsTheScaleFromFixedStepsAndScalesTheOdometry) {
  MotionModelParams params;
  params.odometry_scale_prior_m = 2.0;  // Little prior: the segments decide.
  LearntOdometry odometry(params);
  EXPECT_EQ(odometry.noise_source(), LearntOdometry::NoiseSource::kAlphas);
  const double true_scale = 0.98;  // The robot moves 0.98 m per odometry metre.
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> noise(0.0, 0.002);
  Pose2 raw, ground;
  for (int i = 0; i < 400; ++i) {
    const Pose2 step(0.1, 0.0, i % 50 < 25 ? 0.0 : 0.06);
    raw = raw * step;
    ground = ground * Pose2(true_scale * step.x + noise(rng), noise(rng), step.yaw);
    odometry.AddScan(raw, ground, true);
  }
  std::printf("learnt scale %.4f over %.1f m; noise %s\n", odometry.scale(), odometry.travel_m(),
              odometry.noise_source() == LearntOdometry::NoiseSource::kLearnt ? "learnt" : "not learnt");
  EXPECT_NEAR(odometry.scale(), true_scale, 0.003);
  EXPECT_GT(odometry.travel_m(), 20.0);
  EXPECT_EQ(odometry.noise_source(), LearntOdometry::NoiseSource::kLearnt);
  EXPECT_LT(odometry.ScaleVariance(), params.odometry_scale_sigma * params.odometry_scale_sigma);
  // The next metre of raw odometry, scaled from the last scan.
  const Pose2 ahead = odometry.Scaled(raw * Pose2(1.0, 0.0, 0.0));
  const Pose2 from_last_scan = odometry.Scaled(raw).inverse() * ahead;
  EXPECT_NEAR(from_last_scan.x, odometry.scale(), 1e-9);
}

// Given the noise, it is used as given; without learning, the scale stays.
TEST(LearntOdometry, GivenNoiseAndFixedScaleStayAsGiven) {
  MotionModelParams params;
  params.odometry_along_sigma = 0.02;
  params.odometry_noise_given = true;
  params.learn_odometry_scale = false;
  params.odometry_scale = 1.01;
  LearntOdometry odometry(params);
  Pose2 raw;
  for (int i = 0; i < 100; ++i) {
    raw = raw * Pose2(0.1, 0.0, 0.0);
    odometry.AddScan(raw, raw, true);
  }
  EXPECT_EQ(odometry.noise_source(), LearntOdometry::NoiseSource::kGiven);
  EXPECT_EQ(odometry.error_model().params().along_per_sqrt_m, 0.02);
  EXPECT_EQ(odometry.scale(), 1.01);
  EXPECT_EQ(odometry.ScaleVariance(), params.odometry_scale_sigma * params.odometry_scale_sigma);
}

// The carried estimate along a corridor-like scan: the refinement's
// information fixes one direction only; the estimate takes the scan's
// correction there, keeps its own along the other, and its covariance grows
// there with the odometry (degraded) while the fixed direction stays tight.
TEST(CarriedEstimate, TakesTheScanOnlyWhereItConstrainsAndGrowsElsewhere) {
  const Room room;
  ScanRefinerOptions refiner_options;
  const ScanRefiner refiner(&room.field, refiner_options);
  const ScanBeams beams = room.Beams(kTruth, 180);
  RefineParams params;
  CarriedEstimate carried(params);
  EXPECT_FALSE(carried.active());
  carried.StartAt(kTruth * Pose2(0.02, 0.02, 0.0), Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal());
  carried.SetOdometryAtScan(Pose2());
  // Information along the base's x only (the map frame's direction of yaw 0.4).
  const double c = std::cos(kTruth.yaw), s = std::sin(kTruth.yaw);
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information.topLeftCorner<2, 2>() = 1e6 * Eigen::Vector2d(c, s) * Eigen::Vector2d(c, s).transpose();
  // (A sigma of 1 mm: the 2 cm move is more than 3 of it, so the scan's
  // direction is taken as uncertain as twice the move: not converged yet.)
  carried.TakeConstrained(kTruth, information, refiner, beams);
  carried.EndScan();
  const Pose2 off = kTruth.inverse() * *carried.pose();
  std::printf("after a scan fixing x only: %.4f m along x, %.4f m along y off; sigmas %.4f / %.4f m\n", off.x,
              off.y, PositionSigmas(carried.covariance()).minor, PositionSigmas(carried.covariance()).major);
  EXPECT_NEAR(off.x, 0.0, 1e-6);   // Taken from the scan.
  EXPECT_NEAR(off.y, 0.02, 1e-6);  // Kept: the scan said nothing along it.
  EXPECT_NEAR(PositionSigmas(carried.covariance()).major, 0.04, 1e-6);  // Twice the 2 cm move.
  EXPECT_NEAR(PositionSigmas(carried.covariance()).minor, 0.01, 1e-6);  // y's, as it was.
  EXPECT_TRUE(carried.degraded());  // 4 cm along x: more than degraded_sigma.
  // A tag fix in information form pulls it in; then carried 2 m by the
  // odometry with the alphas' spread, it is degraded again.
  carried.Fuse(kTruth, 1e6 * Eigen::Matrix3d::Identity());
  EXPECT_FALSE(carried.degraded());
  MotionModelParams motion;
  const LearntOdometry alphas(motion);
  carried.Carry(Pose2(2.0, 0.0, 0.0), alphas, Eigen::Vector3d(0.0, 0.01, 1e-4).asDiagonal());
  EXPECT_TRUE(carried.degraded());
  // The fix weighed against the prior: y's 2 cm times 1e-6 / (1e-4 + 1e-6) is left.
  EXPECT_TRUE(twintag::testing::PoseNear(*carried.pose(), kTruth * Pose2(2.0, 0.0, 0.0), 2.5e-4, 1e-5));
  carried.Forget();
  EXPECT_FALSE(carried.active());
}

}  // namespace
}  // namespace twintag::localization
