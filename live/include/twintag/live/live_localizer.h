#pragma once
// The localizer as a live node runs it, without ROS: the streaming localizer
// plus what a robot needs around it. It starts itself from the first tag
// pair (or a user's pose, or the pose file if the first scan agrees), takes
// amcl's commands (initialpose, global_localization: the tags first, then a
// uniform cloud; request_nomotion_update), says its state and why, scores
// every scan, keeps the pose file, and gives map_from_odom for every scan.
// The laser's geometry is taken from the first scan; later scans on another
// beam grid are refused and counted. Not thread-safe: one thread feeds it
// (tag detection runs elsewhere, tag_worker.h).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/enum_names.h"
#include "twintag/live/pose_file.h"
#include "twintag/localization/streaming_localizer.h"

namespace twintag::live {

using localization::LocalizerState;

struct LiveOptions {
  std::string pose_file;  // Empty: the pose is not kept.
  // The saved pose is used only if the first scan fits the map there at
  // least this well (share of beams; <0: the LiDAR gate's gate_min_fit).
  double pose_file_min_fit = -1.0;
  double pose_file_period_s = 2.0;  // Rewritten at most this often (stamp time).
  // global_localization: a tag pair seen at most this long before starts at
  // once; else the node waits this long for one before the uniform cloud.
  double global_tag_max_age_s = 2.0;
  double global_tag_wait_s = 3.0;
  // A scan's geometry must match the first scan's to this (radians).
  double beam_grid_tolerance_rad = 1e-6;

  std::string Check() const;  // Empty if valid, else the field and why.
};

// The state and why, as published.
enum class StateReason {
  kWaitingForScan,        // Nothing heard from the laser yet.
  kWaitingForTags,        // Uninitialized: a tag pair, initialpose or global_localization starts it.
  kWaitingForPose,        // Uninitialized without a tag database.
  kGlobalWaitingForTags,  // global_localization: waiting for a tag pair before the uniform cloud.
  kGlobalConverging,      // A uniform cloud that has not converged.
  kTrackingFromTags,
  kTrackingFromPose,      // initialpose (or a configured pose).
  kTrackingFromPoseFile,  // The saved pose, confirmed by the first scan.
  kTrackingFromGlobal,
  kDoubtfulScanFit,  // The last scan does not fit the estimate (lost if it lasts).
  kDoubtfulSigma,    // The covariance has grown past doubtful_sigma (the odometry carries it).
  kLostSpread,       // The cloud spread out and the scan stopped fitting.
  kLostScanFit,      // The scan has not fit for several scans (a kidnap?).
};
inline constexpr EnumName<StateReason> kStateReasonNames[] = {
    {StateReason::kWaitingForScan, "waiting_for_scan"},
    {StateReason::kWaitingForTags, "waiting_for_tags"},
    {StateReason::kWaitingForPose, "waiting_for_pose"},
    {StateReason::kGlobalWaitingForTags, "global_waiting_for_tags"},
    {StateReason::kGlobalConverging, "global_converging"},
    {StateReason::kTrackingFromTags, "from_tags"},
    {StateReason::kTrackingFromPose, "from_pose"},
    {StateReason::kTrackingFromPoseFile, "from_pose_file"},
    {StateReason::kTrackingFromGlobal, "from_global"},
    {StateReason::kDoubtfulScanFit, "doubtful_scan_fit"},
    {StateReason::kDoubtfulSigma, "doubtful_sigma"},
    {StateReason::kLostSpread, "lost_spread"},
    {StateReason::kLostScanFit, "lost_scan_fit"},
};
inline const char* StateReasonName(StateReason reason) { return NameOf(kStateReasonNames, reason); }

enum class PoseFileOutcome {
  kNotConfigured,
  kAbsent,          // No file yet (first start).
  kUnreadable,      // See pose_file_message.
  kOtherMap,        // Saved for a map of another size or origin.
  kRejectedByScan,  // The first scan does not fit there.
  kSuperseded,      // A command (initialpose, global_localization) came first.
  kUsed,
};
inline constexpr EnumName<PoseFileOutcome> kPoseFileOutcomeNames[] = {
    {PoseFileOutcome::kNotConfigured, "not_configured"},
    {PoseFileOutcome::kAbsent, "absent"},
    {PoseFileOutcome::kUnreadable, "unreadable"},
    {PoseFileOutcome::kOtherMap, "other_map"},
    {PoseFileOutcome::kRejectedByScan, "rejected_by_scan"},
    {PoseFileOutcome::kSuperseded, "superseded"},
    {PoseFileOutcome::kUsed, "used"},
};
inline const char* PoseFileOutcomeName(PoseFileOutcome outcome) {
  return NameOf(kPoseFileOutcomeNames, outcome);
}

struct LiveStatus {
  LocalizerState state = LocalizerState::kUninitialized;
  StateReason reason = StateReason::kWaitingForScan;
  // The last scan's fit at the estimate (share of beams near a wall), 0..1;
  // 0 without a pose.
  double score = 0.0;
  int particles = 0;
  // Tracking, but the scans leave a direction unconstrained (a corridor):
  // the pose is carried by the odometry there; position_sigma_m says how well.
  bool degraded = false;
  double position_sigma_m = 0.0;  // Along the covariance's major axis; 0 without a pose.
};

// Everything a node reports in its diagnostics.
struct LiveCounters {
  long scans = 0;
  long scans_refused = 0;  // Another beam grid than the first scan's.
  long scans_without_pose = 0;
  long filter_updates = 0;
  long tag_batches = 0;
  long fixes_not_ok = 0;           // Too few tags, ambiguous, rejected geometry.
  long fixes_accepted = 0;         // Initialized, relocalized or confirmed.
  long fixes_rejected = 0;         // By the LiDAR gate or by the tracked pose.
  long unknown_tag_sightings = 0;  // Ids the database does not have.
  long lost_events = 0;
  long pose_file_writes = 0;
  long pose_file_write_errors = 0;
};

struct LiveScanOutput {
  bool accepted = false;  // False: refused (see refusal), nothing changed.
  std::string refusal;
  localization::ScanOutput output;
  LiveStatus status;
  // With a pose: the correction a node publishes as map -> odom.
  bool has_pose = false;
  Pose2 map_from_odom;
  Pose2 odom_from_base;
};

struct LiveTagOutput {
  localization::TagOutput output;
  LiveStatus status;
  // The fix was accepted (started, re-localized or fused): publish it.
  bool accepted = false;
};

class LiveLocalizer {
 public:
  // The setup's grid, field and database must outlive it (a null database:
  // LiDAR only); its laser and start-up mode are the first scan's and the
  // live policy's. Throws std::invalid_argument for bad options or params.
  LiveLocalizer(const localization::LocalizerSetup& setup, const LiveOptions& options);
  ~LiveLocalizer();

  // Odometry samples in time order (InputError otherwise).
  void AddOdometry(double t, const Pose2& odom_from_base);
  // The scan at time t with the odometry interpolated there. The first scan
  // fixes `laser`; a scan with another beam grid is refused.
  LiveScanOutput AddScan(double t, const LaserSpec& laser, const Scan& scan);
  // Tag observations from an image taken at time t (any time within the
  // odometry window, e.g. late from the detection thread).
  LiveTagOutput AddTags(double t, const std::vector<localization::TagObservation>& tags);

  // initialpose: the pose at time t, carried to the last scan by odometry.
  // A non-finite pose is refused; a covariance that is not finite and
  // positive definite is replaced by initial_cov_xx / yy / aa. Returns what
  // was refused or replaced ("" if nothing).
  std::string SetInitialPose(double t, const Pose2& map_from_base, const Eigen::Matrix3d& covariance);
  // global_localization: the tags first, then a uniform cloud.
  void GlobalLocalization();
  // request_nomotion_update.
  void RequestNoMotionUpdate();
  // Writes the pose file now if tracking (at shutdown: a robot switched off
  // where it stopped restarts there). False if nothing was written.
  bool SavePose();

  LiveStatus status() const;
  const LiveCounters& counters() const { return counters_; }
  PoseFileOutcome pose_file_outcome() const { return pose_file_outcome_; }
  const std::string& pose_file_message() const { return pose_file_message_; }
  // Null before the first scan.
  const localization::StreamingLocalizer* stream() const { return stream_.get(); }
  std::optional<LaserSpec> laser() const {
    return stream_ ? std::optional<LaserSpec>(setup_.laser) : std::nullopt;
  }

 private:
  std::string CheckGeometry(const LaserSpec& laser, const Scan& scan) const;
  void StartStream(const LaserSpec& laser);
  void TryPoseFile();
  void MaybeSavePose(double t);
  bool WritePose(double t);
  LiveStatus Status() const;

  // Completed at the first scan (its laser) into the stream's.
  localization::LocalizerSetup setup_;
  LiveOptions options_;

  std::unique_ptr<localization::StreamingLocalizer> stream_;
  std::vector<TimedPose2> early_odometry_;  // Before the first scan.
  struct PendingPose {
    double t;
    Pose2 map_from_base;
    Eigen::Matrix3d covariance;
  };
  std::optional<PendingPose> pending_pose_;  // initialpose before the first scan.
  bool pending_global_ = false;
  bool started_from_pose_file_ = false;
  PoseFileOutcome pose_file_outcome_ = PoseFileOutcome::kNotConfigured;
  std::string pose_file_message_;
  std::optional<double> last_scan_t_;
  std::optional<double> global_deadline_;  // Waiting for tags until this stamp.
  struct TagSighting {
    double t;
    std::vector<localization::TagObservation> tags;
  };
  std::optional<TagSighting> last_ok_sighting_;
  std::optional<double> last_pose_save_t_;
  double score_ = 0.0;
  LiveCounters counters_;
};

}  // namespace twintag::live
