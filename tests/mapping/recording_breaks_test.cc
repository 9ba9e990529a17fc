// The front end's break detector (mapping/src/recording_breaks.h).
#include "recording_breaks.h"

#include <gtest/gtest.h>

#include <memory>

#include "local_slam.h"
#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {
namespace {

constexpr double kScanPeriodS = 0.1;

TEST(BreakDetector, JudgesOnlyWithHistoryAndBySuddenDrops) {
  const RecordingBreakOptions options;
  BreakDetector detector(options);
  EXPECT_FALSE(detector.IsSuspect(0.1));  // Nothing seen: no judgement.
  for (int i = 0; i < options.history_scans; ++i) detector.Accept(0.8);
  EXPECT_TRUE(detector.Ready());
  EXPECT_FALSE(detector.IsSuspect(0.6 * 0.8 + 0.01));
  EXPECT_TRUE(detector.IsSuspect(0.6 * 0.8 - 0.01));
}

// A run of suspect scans is a break only once it has lasted: the robot drove
// or turned far enough, or long enough passed. A person in front of a
// standing robot for a few scans is not one.
TEST(BreakDetector, ARunBecomesABreakOnlyWhenItLasts) {
  const RecordingBreakOptions options;
  auto fill = [&](BreakDetector* d) {
    for (int i = 0; i < options.history_scans; ++i) d->Accept(0.8);
  };
  {  // Standing: only time confirms.
    BreakDetector d(options);
    fill(&d);
    double t = 0.0;
    int scans = 0;
    while (!d.AddSuspect(t, Pose2())) {
      t += kScanPeriodS;
      ++scans;
    }
    EXPECT_NEAR(t, options.confirm_seconds, kScanPeriodS + 1e-9);
    EXPECT_EQ(d.SuspectRun(), scans + 1);
  }
  {  // Driving 0.25 m a scan: after 1 m, and no fewer than confirm_scans.
    BreakDetector d(options);
    fill(&d);
    int scans = 1;
    while (!d.AddSuspect(scans * kScanPeriodS, Pose2(0.25, 0.0, 0.0))) ++scans;
    EXPECT_EQ(scans, options.confirm_scans);
  }
  {  // A match in between ends the run.
    BreakDetector d(options);
    fill(&d);
    for (int i = 0; i < options.confirm_scans - 1; ++i) EXPECT_FALSE(d.AddSuspect(i, Pose2(0.5, 0.0, 0.0)));
    d.Accept(0.8);
    EXPECT_EQ(d.SuspectRun(), 0);
    EXPECT_FALSE(d.AddSuspect(10.0, Pose2(0.5, 0.0, 0.0)));
  }
}

// A run that starts at a gap in the recording the odometry crossed is the
// unseen motion's, not a kidnap; a gap the odometry says nothing of, or a
// run without a gap, is judged as before.
TEST(BreakDetector, ARunAfterAGapTheOdometryCrossedIsNotAKidnap) {
  const RecordingBreakOptions options;
  const double gap = options.gap_seconds + 1.0;
  auto run_from = [&](double t_before, double t_first, const Pose2& first_step, const Pose2& second_step) {
    auto d = std::make_unique<BreakDetector>(options);
    for (int i = 0; i < options.history_scans; ++i) d->Accept(0.8);
    d->SeeScan(t_before);
    d->SeeScan(t_first);
    d->AddSuspect(t_first, first_step);
    d->SeeScan(t_first + kScanPeriodS);
    d->AddSuspect(t_first + kScanPeriodS, second_step);
    return d;
  };
  const Pose2 turned(0.1, 0.0, 2.0 * options.gap_min_turn_rad),
      drove(2.0 * options.gap_min_travel_m, 0.0, 0.0);
  EXPECT_TRUE(run_from(0.0, gap, turned, Pose2())->RunFollowsCrossedGap());
  EXPECT_TRUE(run_from(0.0, gap, drove, Pose2())->RunFollowsCrossedGap());
  // A log whose scans carry the odometry last received: the motion one scan late.
  EXPECT_TRUE(run_from(0.0, gap, Pose2(), turned)->RunFollowsCrossedGap());
  EXPECT_FALSE(run_from(0.0, gap, Pose2(), Pose2())->RunFollowsCrossedGap());  // Carried, wheels still.
  EXPECT_FALSE(run_from(0.0, kScanPeriodS, turned, turned)->RunFollowsCrossedGap());  // No gap.
}

TEST(BreakDetector, OptionsAreChecked) {
  EXPECT_EQ(RecordingBreakOptions().Check(), "");
  RecordingBreakOptions o;
  o.score_ratio = 1.0;
  EXPECT_NE(o.Check(), "");
  o = RecordingBreakOptions();
  o.confirm_seconds = 0.0;
  EXPECT_NE(o.Check(), "");
  o = RecordingBreakOptions();
  o.gap_seconds = 0.0;
  EXPECT_NE(o.Check(), "");
  EXPECT_EQ(PieceJoinOptions().Check(), "");
  PieceJoinOptions j;
  j.max_every_n_nodes = j.every_n_nodes - 1;
  EXPECT_NE(j.Check(), "");
  j = PieceJoinOptions();
  j.max_contradicted = 1.5;
  EXPECT_NE(j.Check(), "");
  j = PieceJoinOptions();
  j.contradiction.free_probability = 0.7;
  EXPECT_NE(j.Check(), "");
}

TEST(BreakDetector, OptionsFileReadsBreaksAndJoinAndRefusesUnknownKeys) {
  twintag::testing::TempDir dir;
  twintag::testing::WriteText(dir / "o.yaml",
                              "breaks: {enabled: false, confirm_travel: 2.5, gap_seconds: 4}\n"
                              "join: {confirmations: 3, contradicted_ratio: 6, contradicted_floor: 0.1}\n");
  const MapBuilderOptions o = ReadMapBuilderOptions(dir / "o.yaml");
  EXPECT_FALSE(o.breaks.enabled);
  EXPECT_EQ(o.breaks.confirm_travel_m, 2.5);
  EXPECT_EQ(o.breaks.gap_seconds, 4.0);
  EXPECT_EQ(o.join.confirmations, 3);
  EXPECT_EQ(o.join.contradicted_ratio, 6.0);
  EXPECT_EQ(o.join.contradicted_floor, 0.1);
  twintag::testing::WriteText(dir / "bad.yaml", "join: {confirmation: 3}\n");
  EXPECT_THROW(ReadMapBuilderOptions(dir / "bad.yaml"), InputError);
  twintag::testing::WriteText(dir / "impossible.yaml", "breaks: {score_ratio: 1.5}\n");
  EXPECT_THROW(ReadMapBuilderOptions(dir / "impossible.yaml"), InputError);
  // The least bar may not lie above the most.
  twintag::testing::WriteText(dir / "floor.yaml", "join: {contradicted_floor: 0.5}\n");
  EXPECT_THROW(ReadMapBuilderOptions(dir / "floor.yaml"), InputError);
}

// The recording's typical contradiction: a median to 0.001, -1 before any.
TEST(FractionMedian, MedianOfTheSamplesToAThousandth) {
  FractionMedian median;
  EXPECT_EQ(median.Median(), -1.0);
  for (double f : {0.004, 0.006, 0.3, 0.0061, 0.005}) median.Add(f);
  EXPECT_NEAR(median.Median(), 0.006, 1e-12);
  median.Add(2.0);   // Clamped to 1.
  median.Add(-1.0);  // Clamped to 0.
  EXPECT_NEAR(median.Median(), 0.006, 1e-12);
}

}  // namespace
}  // namespace twintag::mapping
