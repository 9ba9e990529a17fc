#include "twintag/evaluation/run_scoring.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twintag::evaluation {
namespace {

constexpr double kTolerance = 1e-9;

// The robot drives along x at 1 m/s from t = 0 to t = 10.
std::vector<TimedPose2> StraightTruth() {
  std::vector<TimedPose2> truth;
  for (int i = 0; i <= 100; ++i) truth.push_back({0.1 * i, Pose2(0.1 * i, 0.0, 0.0)});
  return truth;
}

TEST(RunScorer, ScoresTheFirstFixTrackingTimeAndConfidentlyWrongTime) {
  RunScorer scorer(StraightTruth(), {});
  scorer.OnScan(0.5, 0.5, false, std::nullopt, false);  // Not started: not scored.
  scorer.OnInitialized(1.0, Pose2(1.03, 0.04, 0.01));
  scorer.OnInitialized(2.0, Pose2(5.0, 0.0, 0.0));  // Only the first start counts.
  for (int i = 0; i < 10; ++i) {
    const double t = 1.0 + 0.5 * i;
    // 0.6 m off for the last three scans: tracking, but confidently wrong.
    const double error = i >= 7 ? 0.6 : 0.0;
    scorer.OnScan(t, 0.5, true, Pose2(t, error, 0.0), false);
  }
  std::vector<std::string> warnings;
  const RunScore score = scorer.Finish(&warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(*score.first_fix_error_m, 0.05, kTolerance);
  EXPECT_NEAR(*score.first_fix_error_deg, 0.01 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(score.tracking_s, 5.0, kTolerance);
  EXPECT_NEAR(score.confidently_wrong_s, 1.5, kTolerance);
  EXPECT_NEAR(score.tracking_error_above_0_2m_s, 1.5, kTolerance);
  EXPECT_NEAR(*score.ate_max_m, 0.6, kTolerance);
  EXPECT_NEAR(*score.ate_rmse_m, std::sqrt(3 * 0.36 / 10), kTolerance);
}

TEST(RunScorer, ADoubtfulPoseIsScoredForAccuracyNotAsAClaim) {
  RunScorer scorer(StraightTruth(), {});
  for (int i = 0; i < 10; ++i) {
    const double t = 1.0 + 0.5 * i;
    // The last four 0.3 m off, three of them while the localizer said doubtful.
    const double error = i >= 6 ? 0.3 : 0.0;
    scorer.OnScan(t, 0.5, true, Pose2(t, error, 0.0), false, false, std::nullopt, /*doubtful=*/i >= 7);
  }
  std::vector<std::string> warnings;
  const RunScore score = scorer.Finish(&warnings);
  EXPECT_NEAR(score.tracking_s, 3.5, kTolerance);
  EXPECT_NEAR(score.tracking_error_above_0_2m_s, 0.5, kTolerance);
  EXPECT_NEAR(score.doubtful_s, 1.5, kTolerance);
  EXPECT_NEAR(score.doubtful_error_above_0_2m_s, 1.5, kTolerance);
  EXPECT_NEAR(*score.ate_rmse_m, std::sqrt(4 * 0.09 / 10), kTolerance);  // Over every followed pose.
  EXPECT_NEAR(*score.ate_rmse_tracking_only_m, std::sqrt(0.09 / 7), kTolerance);
}

TEST(RunScorer, ScoresDegradedTimeTheWorstErrorElsewhereAndTheNeesAlongAndAcross) {
  RunScorer scorer(StraightTruth(), {{7.0, 8.0}});
  // Covariance: 0.2 m along x (the major axis), 0.01 m across.
  Eigen::Matrix3d covariance = Eigen::Vector3d(0.04, 0.0001, 0.001).asDiagonal();
  scorer.OnScan(1.0, 1.0, true, Pose2(1.02, 0.01, 0.0), false, false, covariance);  // NEES 0.01 + 1.
  scorer.OnScan(2.0, 1.0, true, Pose2(2.4, 0.0, 0.0), false, true, covariance);     // Degraded: 4 + 0.
  scorer.OnScan(3.0, 1.0, true, Pose2(3.0, -0.03, 0.0), false, false, covariance);  // 0 + 9.
  scorer.OnScan(7.5, 1.0, true, Pose2(2.0, 0.0, 0.0), false, false, covariance);    // Inside the kidnap.
  std::vector<std::string> warnings;
  const RunScore score = scorer.Finish(&warnings);
  EXPECT_NEAR(score.degraded_s, 1.0, kTolerance);
  ASSERT_TRUE(score.max_error_not_degraded_m && score.position_nees_major && score.position_nees_minor);
  EXPECT_NEAR(*score.max_error_not_degraded_m, 0.03, 1e-9);
  EXPECT_NEAR(*score.position_nees_major, (0.01 + 4.0 + 0.0) / 3, 1e-9);
  EXPECT_NEAR(*score.position_nees_minor, (1.0 + 0.0 + 9.0) / 3, 1e-9);
}

TEST(RunScorer, FollowsAKidnapFromDetectionToRecovery) {
  RunScorer scorer(StraightTruth(), {{4.0, 5.0}});
  scorer.OnInitialized(0.0, Pose2());
  scorer.OnScan(3.0, 1.0, true, Pose2(3.0, 0.0, 0.0), false);
  scorer.OnScan(4.5, 1.0, true, Pose2(2.0, 0.0, 0.0), false);  // Wrong, inside the kidnap.
  scorer.OnScan(4.8, 1.0, false, Pose2(2.0, 0.0, 0.0), true);  // Lost: detected.
  scorer.OnTagFix(4.9, true, false);                           // Before the put-down: not the next fix.
  scorer.OnTagFix(5.2, true, true);
  scorer.OnScan(5.5, 1.0, true, Pose2(5.8, 0.0, 0.0), false);  // 0.3 m off: not recovered yet.
  scorer.OnScan(6.0, 1.0, true, Pose2(6.1, 0.0, 0.0), false);  // Recovered.
  scorer.OnScan(7.0, 1.0, true, Pose2(7.0, 0.0, 0.0), false);
  std::vector<std::string> warnings;
  const RunScore score = scorer.Finish(&warnings);
  ASSERT_EQ(score.kidnaps.size(), 1u);
  const KidnapOutcome& k = score.kidnaps[0];
  EXPECT_NEAR(*k.detected_t, 4.8, kTolerance);
  EXPECT_NEAR(*k.next_fix_t, 5.2, kTolerance);
  EXPECT_NEAR(*k.recovered_t, 6.0, kTolerance);
  // Outside the kidnap (pick-up to recovery) only t = 3 and t = 7 remain.
  EXPECT_NEAR(*score.ate_rmse_outside_kidnaps_m, 0.0, kTolerance);
  EXPECT_GT(*score.ate_rmse_m, 0.3);
}

TEST(RunScorer, WarnsWhenNoPoseFallsInsideTheTruth) {
  RunScorer scorer(StraightTruth(), {});
  scorer.OnScan(20.0, 1.0, true, Pose2(20.0, 0.0, 0.0), false);
  std::vector<std::string> warnings;
  const RunScore score = scorer.Finish(&warnings);
  EXPECT_FALSE(score.ate_rmse_m);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("time span"), std::string::npos);
  EXPECT_EQ(score.tracking_s, 0.0);  // No truth at t = 20.
}

}  // namespace
}  // namespace twintag::evaluation
