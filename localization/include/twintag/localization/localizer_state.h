#pragma once
// The localizer's state and why, one of its parts: a small function from what
// one scan says (the cloud's shape after a filter update, the scan's fit at
// the estimate, the estimate's sigma) to tracking, doubtful or lost.

#include "twintag/common/enum_names.h"
#include "twintag/localization/amcl_params.h"

namespace twintag::localization {

// kDoubtful: between tracking and lost. The estimate is still followed and
// published, but a navigation stack should not trust it to tracking's
// precision: the last scan stopped fitting it (lost if that lasts
// lost_fit_scans scans), or its covariance has grown past doubtful_sigma.
enum class LocalizerState { kUninitialized, kTracking, kDoubtful, kLost };
enum class InitSource { kNone, kTags, kGlobal, kPose };
// Why the state is lost: the cloud spread out while the scan stopped
// fitting, or the scan fit stayed low for lost_fit_scans scans.
enum class LostReason { kNone, kSpread, kScanFit };
// Why the state is doubtful (the scan fit wins when both hold).
enum class DoubtReason { kNone, kScanFit, kSigma };
inline constexpr EnumName<LocalizerState> kLocalizerStateNames[] = {
    {LocalizerState::kUninitialized, "uninitialized"},
    {LocalizerState::kTracking, "tracking"},
    {LocalizerState::kDoubtful, "doubtful"},
    {LocalizerState::kLost, "lost"},
};
inline const char* LocalizerStateName(LocalizerState state) { return NameOf(kLocalizerStateNames, state); }
inline constexpr EnumName<InitSource> kInitSourceNames[] = {
    {InitSource::kNone, "none"},
    {InitSource::kTags, "tags"},
    {InitSource::kGlobal, "global"},
    {InitSource::kPose, "pose"},
};
inline const char* InitSourceName(InitSource source) { return NameOf(kInitSourceNames, source); }
inline constexpr EnumName<LostReason> kLostReasonNames[] = {
    {LostReason::kNone, "none"},
    {LostReason::kSpread, "spread"},
    {LostReason::kScanFit, "scan_fit"},
};
inline const char* LostReasonName(LostReason reason) { return NameOf(kLostReasonNames, reason); }
inline constexpr EnumName<DoubtReason> kDoubtReasonNames[] = {
    {DoubtReason::kNone, "none"},
    {DoubtReason::kScanFit, "scan_fit"},
    {DoubtReason::kSigma, "sigma"},
};
inline const char* DoubtReasonName(DoubtReason reason) { return NameOf(kDoubtReasonNames, reason); }

struct TrackingStatus {
  LocalizerState state = LocalizerState::kUninitialized;
  LostReason lost_reason = LostReason::kNone;
  DoubtReason doubt_reason = DoubtReason::kNone;
  int low_fit_scans = 0;  // Scans in a row whose fit was below lost_fit.
};

// The filter's best cluster after an update.
struct CloudShape {
  bool wide = false;   // Spread past lost_var_* (or a weak best cluster).
  bool tight = false;  // Converged (converged_var_*, converged_cluster_weight).
};

// What one usable scan says about the estimate.
struct ScanEvidence {
  bool updated = false;  // The filter corrected on this scan (else `cloud` says nothing).
  CloudShape cloud;
  double fit = 0.0;               // Share of the beams near a wall at the estimate.
  double position_sigma_m = 0.0;  // The estimate's, along its major axis.
  bool started_from_tags = false;
  // The LiDAR may leave `lost` by itself (lidar_relocalization, or no tags to wait for).
  bool lidar_relocalizes = false;
};

struct StateChange {
  bool became_lost = false;
  bool became_doubtful = false;  // Tracking -> doubtful.
};

// Moves *status on by one scan.
StateChange StepState(const ScanEvidence& scan, const RecoveryParams& recovery, double gate_min_fit,
                      TrackingStatus* status);

}  // namespace twintag::localization
