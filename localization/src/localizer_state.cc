#include "twintag/localization/localizer_state.h"

namespace twintag::localization {

StateChange StepState(const ScanEvidence& scan, const RecoveryParams& recovery, double gate_min_fit,
                      TrackingStatus* status) {
  StateChange change;
  TrackingStatus& s = *status;
  s.low_fit_scans = scan.fit < recovery.lost_fit ? s.low_fit_scans + 1 : 0;
  const bool fits = scan.fit >= gate_min_fit;
  switch (s.state) {
    case LocalizerState::kUninitialized:
      if (scan.updated && !scan.started_from_tags && scan.cloud.tight && fits)
        s.state = LocalizerState::kTracking;
      break;
    case LocalizerState::kTracking:
    case LocalizerState::kDoubtful: {
      // A wide cloud alone is not lost while the scan still fits the refined
      // estimate: nav2's likelihood is flat enough for the cloud to diffuse
      // over a long straight run without the pose being wrong.
      if ((scan.cloud.wide && !fits) || s.low_fit_scans >= recovery.lost_fit_scans) {
        s.state = LocalizerState::kLost;
        s.doubt_reason = DoubtReason::kNone;
        s.lost_reason =
            s.low_fit_scans >= recovery.lost_fit_scans ? LostReason::kScanFit : LostReason::kSpread;
        change.became_lost = true;
        break;
      }
      // Doubt at once, act (lost) only if it lasts: one scan that does not fit
      // is as often a crowd in front of the laser as a kidnap.
      const bool sigma_wide =
          recovery.doubtful_sigma > 0.0 && scan.position_sigma_m > recovery.doubtful_sigma;
      s.doubt_reason = s.low_fit_scans > 0 ? DoubtReason::kScanFit
                       : sigma_wide        ? DoubtReason::kSigma
                                           : DoubtReason::kNone;
      const LocalizerState before = s.state;
      s.state = s.doubt_reason == DoubtReason::kNone ? LocalizerState::kTracking : LocalizerState::kDoubtful;
      change.became_doubtful = before == LocalizerState::kTracking && s.state == LocalizerState::kDoubtful;
      break;
    }
    case LocalizerState::kLost:
      if (scan.updated && scan.lidar_relocalizes && scan.cloud.tight && fits) {
        s.state = LocalizerState::kTracking;
        s.lost_reason = LostReason::kNone;
        s.low_fit_scans = 0;
      }
      break;
  }
  return change;
}

}  // namespace twintag::localization
