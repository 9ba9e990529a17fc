// The localizer's state function (localizer_state.h) on its own: what one
// scan's evidence does to tracking, doubtful and lost, and why.
#include "twintag/localization/localizer_state.h"

#include <gtest/gtest.h>

namespace twintag::localization {
namespace {

const RecoveryParams kRecovery;  // lost_fit 0.5, lost_fit_scans 5, doubtful_sigma 0.1 m.
constexpr double kGateMinFit = 0.6;

ScanEvidence Fitting(double fit = 0.9) {
  ScanEvidence e;
  e.fit = fit;
  e.position_sigma_m = 0.01;
  return e;
}

TrackingStatus Tracking() {
  TrackingStatus s;
  s.state = LocalizerState::kTracking;
  return s;
}

// One scan that does not fit is doubt, not lost; lost_fit_scans in a row is
// lost (a kidnap), and a fitting scan between ends the run.
TEST(LocalizerState, ALowFitIsDoubtAtOnceAndLostOnlyIfItLasts) {
  TrackingStatus s = Tracking();
  StateChange change = StepState(Fitting(0.3), kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kDoubtful);
  EXPECT_EQ(s.doubt_reason, DoubtReason::kScanFit);
  EXPECT_TRUE(change.became_doubtful);
  StepState(Fitting(0.9), kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kTracking);
  EXPECT_EQ(s.low_fit_scans, 0);
  for (int k = 1; k < kRecovery.lost_fit_scans; ++k) {
    change = StepState(Fitting(0.3), kRecovery, kGateMinFit, &s);
    EXPECT_EQ(s.state, LocalizerState::kDoubtful) << k;
    EXPECT_FALSE(change.became_lost);
  }
  change = StepState(Fitting(0.3), kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kLost);
  EXPECT_EQ(s.lost_reason, LostReason::kScanFit);
  EXPECT_EQ(s.doubt_reason, DoubtReason::kNone);
  EXPECT_TRUE(change.became_lost);
}

// A covariance grown past doubtful_sigma is doubt (the odometry carries the
// pose); 0 turns that off.
TEST(LocalizerState, AWideSigmaIsDoubtUnlessTurnedOff) {
  TrackingStatus s = Tracking();
  ScanEvidence e = Fitting();
  e.position_sigma_m = 0.15;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kDoubtful);
  EXPECT_EQ(s.doubt_reason, DoubtReason::kSigma);
  RecoveryParams never = kRecovery;
  never.doubtful_sigma = 0.0;
  StepState(e, never, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kTracking);
}

// A wide cloud is lost only when the scan stops fitting too.
TEST(LocalizerState, AWideCloudIsLostOnlyWhenTheScanDoesNotFit) {
  TrackingStatus s = Tracking();
  ScanEvidence e = Fitting(0.8);
  e.updated = true;
  e.cloud.wide = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kTracking);
  e.fit = 0.55;  // Below the gate, above lost_fit: not a low-fit scan.
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kLost);
  EXPECT_EQ(s.lost_reason, LostReason::kSpread);
}

// A global start tracks once its cloud is tight and the scan fits; a tag
// start is tracked by the tag fix itself, never here.
TEST(LocalizerState, AGlobalStartTracksOnceConverged) {
  TrackingStatus s;
  ScanEvidence e = Fitting();
  e.updated = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kUninitialized);  // Not tight yet.
  e.cloud.tight = true;
  e.started_from_tags = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kUninitialized);
  e.started_from_tags = false;
  e.updated = false;  // No update: the cloud's shape is old.
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kUninitialized);
  e.updated = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kTracking);
}

// Lost waits for the tags unless the LiDAR may relocalize (no tag database,
// or lidar_relocalization).
TEST(LocalizerState, LostLeavesByLidarOnlyWhenAllowed) {
  TrackingStatus s;
  s.state = LocalizerState::kLost;
  s.lost_reason = LostReason::kScanFit;
  ScanEvidence e = Fitting();
  e.updated = true;
  e.cloud.tight = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kLost);
  e.lidar_relocalizes = true;
  StepState(e, kRecovery, kGateMinFit, &s);
  EXPECT_EQ(s.state, LocalizerState::kTracking);
  EXPECT_EQ(s.lost_reason, LostReason::kNone);
  EXPECT_EQ(s.low_fit_scans, 0);
}

}  // namespace
}  // namespace twintag::localization
