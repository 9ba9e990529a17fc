// The worlds where AMCL is weakest (fast variants, LiDAR only, started at the
// world's start pose), three seeds each:
// - the long corridor (data/worlds/corridor.yaml): a 2D LiDAR with a 12 m
//   range cannot tell how far along it the robot is. The localizer must say
//   so (degraded) instead of tracking confidently, keep the error small
//   wherever it does not, and give a covariance that is not overconfident
//   along or across the corridor;
// - the rack hall (data/worlds/rackhall.yaml): identical pallets at a 1.5 m
//   pitch; no offset by a pitch, no loss (the classic filter's best cluster
//   jumps to a look-alike aisle at the first turn).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "testing/temp_dir.h"
#include "twintag/common/angles.h"
#include "twintag/replay/localize_job.h"
#include "twintag/sim/simulator.h"

namespace twintag::replay {
namespace {

using twintag::testing::TempDir;

LocalizeSummary SimulateAndLocalize(const TempDir& dir, const std::string& world, int seed,
                                    const Pose2& start, const std::string& params_yaml = "") {
  sim::SimulateOptions sim_options;
  sim_options.world_file = twintag::testing::SourceDir() + "/data/worlds/" + world + ".yaml";
  sim_options.variant = "fast";
  sim_options.out_dir = dir / "dataset";
  sim_options.seed = seed;
  sim_options.render_images = false;
  sim_options.progress = false;
  sim::RunSimulation(sim_options);
  LocalizeOptions o;
  o.dataset_dir = dir / "dataset";
  o.map_yaml = dir / "dataset/truth/map.yaml";
  o.out_dir = dir / "run";
  o.progress = false;
  o.init.kind = localization::InitMode::Kind::kPose;
  o.init.pose = start;
  if (!params_yaml.empty()) {
    o.params_path = dir / "amcl.yaml";
    twintag::testing::WriteText(o.params_path, params_yaml);
  }
  const LocalizeSummary s = RunLocalization(o);
  if (s.score && s.score->max_error_not_degraded_m && s.score->position_nees_major) {
    std::printf(
        "%s seed %d: worst error while not degraded %.3f m, degraded %.1f s of %.1f s, above 0.2 m %.1f s "
        "tracking, doubtful %.1f s (%.1f s above 0.2 m), ATE %.3f m, NEES %.2f major %.2f minor, lost %d, "
        "filter re-seeded %d, odometry noise %.4f m per sqrt m\n",
        world.c_str(), seed, *s.score->max_error_not_degraded_m, s.score->degraded_s,
        s.score->tracking_s + s.score->doubtful_s, s.score->tracking_error_above_0_2m_s, s.score->doubtful_s,
        s.score->doubtful_error_above_0_2m_s, *s.score->ate_rmse_m, *s.score->position_nees_major,
        *s.score->position_nees_minor, s.counts.lost_events, s.counts.filter_reseeds,
        s.counts.odometry_along_sigma);
  }
  return s;
}

// Corridor, measured over seeds 1-3 (printed): worst error while not degraded
// 15-18 mm (the target is 5 cm), degraded 39.0 s of 67.7 s, ATE
// 49-100 mm (the odometry's own drift over the 35 m the scans cannot see: seed
// 2's over-reports by 2.7%; the scale learnt on the way comes too late on a
// one-way drive), position NEES 0.28-0.32 along the corridor (the nav2
// alphas' spread: the scans fix under 10 m before the corridor, too little to
// learn the odometry's noise on a one-way drive) and 0.19-0.20 across it. The
// NEES bounds say the covariance is neither overconfident nor uselessly wide.
// Above 0.2 m while tracking: 0 s; doubtful 38.4-38.6 s, all of seeds 2 and
// 3's 5.0 and 2.2 s above 0.2 m in it.
constexpr double kCorridorNotDegradedMaxErrorM = 0.05;
constexpr double kCorridorMinDegradedS = 30.0;
constexpr double kCorridorMaxAteM = 0.12;
constexpr double kCorridorMinDoubtfulS = 30.0;
constexpr double kMaxNees = 1.0;
constexpr double kMinNees = 0.1;

class Corridor : public ::testing::TestWithParam<int> {};

TEST_P(Corridor, SaysDegradedAlongTheCorridorAndIsRightElsewhere) {
  TempDir dir;
  const LocalizeSummary s = SimulateAndLocalize(dir, "corridor", GetParam(), Pose2(3.0, 1.2, kPi));
  ASSERT_TRUE(s.score && s.score->max_error_not_degraded_m && s.score->position_nees_major);
  EXPECT_LT(*s.score->max_error_not_degraded_m, kCorridorNotDegradedMaxErrorM);
  EXPECT_GT(s.score->degraded_s, kCorridorMinDegradedS);
  EXPECT_EQ(s.score->tracking_error_above_0_2m_s, 0.0);
  EXPECT_GT(s.score->doubtful_s, kCorridorMinDoubtfulS);
  EXPECT_LT(*s.score->ate_rmse_m, kCorridorMaxAteM);
  EXPECT_LT(*s.score->position_nees_major, kMaxNees);
  EXPECT_LT(*s.score->position_nees_minor, kMaxNees);
  EXPECT_GT(*s.score->position_nees_major, kMinNees);
  EXPECT_GT(*s.score->position_nees_minor, kMinNees);
  EXPECT_EQ(s.counts.lost_events, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, Corridor, ::testing::Values(1, 2, 3));

// The same corridor with the odometry's distance scale known (the simulator's
// odometry reports 1% too far; a commissioning drive's map learns it: the
// rack hall's 0.9896, the factory's 0.9946): the estimate carried through the
// 35 m the scans cannot see is no longer 1% long. Measured over seeds 1-3
// (printed): above 0.2 m 0 s in all, ATE 30-34 mm (without the scale, as
// above: 5.0 s and 2.2 s above 0.2 m on seeds 2 and 3, ATE 49-100 mm).
constexpr double kKnownScaleMaxAteM = 0.05;

class CorridorKnownScale : public ::testing::TestWithParam<int> {};

TEST_P(CorridorKnownScale, CarriesTheEstimateAtTheOdometrysTrueLength) {
  TempDir dir;
  const LocalizeSummary s = SimulateAndLocalize(dir, "corridor", GetParam(), Pose2(3.0, 1.2, kPi),
                                                "twintag: {odometry_scale: 0.9901}\n");
  ASSERT_TRUE(s.score && s.score->ate_rmse_m);
  EXPECT_EQ(s.score->tracking_error_above_0_2m_s, 0.0);
  EXPECT_LT(*s.score->ate_rmse_m, kKnownScaleMaxAteM);
  EXPECT_LT(*s.score->max_error_not_degraded_m, kCorridorNotDegradedMaxErrorM);
  EXPECT_EQ(s.counts.lost_events, 0);
  EXPECT_NEAR(s.counts.odometry_scale, 0.9901, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Seeds, CorridorKnownScale, ::testing::Values(1, 2, 3));

// The same corridor with the odometry's calibration a commissioning drive
// gives: what `twintag map` wrote into odometry.yaml on the full variant of
// each seed (its round trip: the scale, the travel it was learnt over, the
// noise about it). Its estimate grows by the odometry's noise and its scale's
// error, not by nav2's alphas, so the covariance along the corridor is
// honest. Measured over seeds 1-3 (printed): NEES along 0.51-1.13 (with the
// alphas 0.27-0.32), across 0.18-0.33 (the scan's information, unchanged);
// worst error while not degraded 15-32 mm, degraded 34-37 s (39 s with the
// alphas). Seed 2's drive learnt a scale 0.9% off (1.5 of its sigmas): 3.0 s
// above 0.2 m, every second of it flagged degraded.
struct Commissioned {
  int seed;
  const char* params;
};

void PrintTo(const Commissioned& c, std::ostream* os) { *os << "seed_" << c.seed; }

class CorridorCommissioned : public ::testing::TestWithParam<Commissioned> {};

constexpr double kHonestMinNees = 0.3;
constexpr double kHonestMaxNees = 2.5;

TEST_P(CorridorCommissioned, CovarianceAlongTheCorridorIsHonest) {
  TempDir dir;
  const LocalizeSummary s =
      SimulateAndLocalize(dir, "corridor", GetParam().seed, Pose2(3.0, 1.2, kPi), GetParam().params);
  ASSERT_TRUE(s.score && s.score->max_error_not_degraded_m && s.score->position_nees_major);
  EXPECT_GT(*s.score->position_nees_major, kHonestMinNees);
  EXPECT_LT(*s.score->position_nees_major, kHonestMaxNees);
  EXPECT_GT(*s.score->position_nees_minor, kMinNees);
  EXPECT_LT(*s.score->position_nees_minor, kMaxNees);
  EXPECT_LT(*s.score->max_error_not_degraded_m, kCorridorNotDegradedMaxErrorM);
  EXPECT_EQ(s.counts.lost_events, 0);
}

// odometry_scale_sigma: the along noise over the square root of the travel
// (what localize derives from the map folder's file).
INSTANTIATE_TEST_SUITE_P(
    Seeds, CorridorCommissioned,
    ::testing::Values(
        Commissioned{
            1,
            "twintag: {odometry_scale: 0.990162, odometry_scale_prior_m: 12.3, odometry_scale_sigma: "
            "0.005377, odometry_along_sigma: 0.018857, odometry_lateral_sigma: 0.002448, "
            "odometry_yaw_sigma_per_m: 0.0, odometry_yaw_sigma_per_rad: 0.090843}\n"},
        Commissioned{
            2,
            "twintag: {odometry_scale: 0.999296, odometry_scale_prior_m: 11.3, odometry_scale_sigma: "
            "0.006263, odometry_along_sigma: 0.021053, odometry_lateral_sigma: 0.003180, "
            "odometry_yaw_sigma_per_m: 0.0, odometry_yaw_sigma_per_rad: 0.085559}\n"},
        Commissioned{
            3,
            "twintag: {odometry_scale: 0.995911, odometry_scale_prior_m: 15.5, odometry_scale_sigma: "
            "0.006662, odometry_along_sigma: 0.026229, odometry_lateral_sigma: 0.002602, "
            "odometry_yaw_sigma_per_m: 0.0, odometry_yaw_sigma_per_rad: 0.086481}\n"}),
    [](const ::testing::TestParamInfo<Commissioned>& seed_info) {
      return std::to_string(seed_info.param.seed);
    });

// Rack hall, measured over seeds 1-3: ATE 3 mm, worst error 9-10 mm, never
// degraded, never lost (the binary before the degeneracy-aware estimate: ATE
// 107-269 mm, lost once in every seed). Bounds: the targets. The
// truth map has no odometry.yaml: the odometry's noise is learnt on the way
// (the simulator's 0.02 m per sqrt m; measured 0.0202-0.0217).
constexpr double kRackHallMaxErrorM = 0.05;
constexpr double kRackHallMaxAteM = 0.01;
constexpr double kTrueOdometryAlongSigma = 0.02;
constexpr double kLearntNoiseTolerance = 0.15;  // Relative.

class RackHall : public ::testing::TestWithParam<int> {};

TEST_P(RackHall, TracksAlongIdenticalPalletsWithoutSlippingAPitch) {
  TempDir dir;
  const LocalizeSummary s = SimulateAndLocalize(dir, "rackhall", GetParam(), Pose2(1.5, 6.1, 0.0));
  ASSERT_TRUE(s.score && s.score->max_error_not_degraded_m && s.score->ate_rmse_m);
  EXPECT_LT(*s.score->max_error_not_degraded_m, kRackHallMaxErrorM);
  EXPECT_LT(*s.score->ate_rmse_m, kRackHallMaxAteM);
  EXPECT_EQ(s.score->tracking_error_above_0_2m_s, 0.0);
  EXPECT_EQ(s.counts.lost_events, 0);
  EXPECT_LT(*s.score->position_nees_major, kMaxNees);
  EXPECT_LT(*s.score->position_nees_minor, kMaxNees);
  EXPECT_NEAR(s.counts.odometry_along_sigma, kTrueOdometryAlongSigma,
              kLearntNoiseTolerance * kTrueOdometryAlongSigma);
  EXPECT_NE(s.covariance_growth.find("learnt from them"), std::string::npos) << s.covariance_growth;
}

INSTANTIATE_TEST_SUITE_P(Seeds, RackHall, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace twintag::replay
