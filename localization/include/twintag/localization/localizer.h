#pragma once
// The runtime localizer: AMCL tracking, started and re-started from AprilTag
// fixes that pass the LiDAR agreement gate, with lost / kidnap detection from
// the particle spread and the scan fit (the paper's Fig. 2c). Feed it scans
// and tag sightings in time order with the odometry at their times.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/enum_names.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/carried_estimate.h"
#include "twintag/localization/learnt_odometry.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/localizer_setup.h"
#include "twintag/localization/localizer_state.h"
#include "twintag/localization/odometry_error_model.h"
#include "twintag/localization/particle_filter.h"
#include "twintag/localization/scan_refiner.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/mapping/odometry_scale.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {

// What the localizer did with one tag sighting.
enum class TagDecision {
  kNoFix,             // The fix itself was not ok (too few tags, ambiguous, rejected).
  kNoScanYet,         // Nothing to gate against.
  kGateRejected,      // The scan does not fit the map at the tag pose.
  kInitialized,       // Started (or re-started from lost) at the tag pose.
  kRelocalized,       // Tracking disagreed, the tags won: a kidnap.
  kConfirmed,         // Agreed with the tracked pose (and was fused).
  kConflictRejected,  // Disagreed, and the scan fits the tracked pose better.
};
inline constexpr EnumName<TagDecision> kTagDecisionNames[] = {
    {TagDecision::kNoFix, "no_fix"},
    {TagDecision::kNoScanYet, "no_scan_yet"},
    {TagDecision::kGateRejected, "gate_rejected"},
    {TagDecision::kInitialized, "initialized"},
    {TagDecision::kRelocalized, "relocalized"},
    {TagDecision::kConfirmed, "confirmed"},
    {TagDecision::kConflictRejected, "conflict_rejected"},
};
inline const char* TagDecisionName(TagDecision decision) { return NameOf(kTagDecisionNames, decision); }

struct TagSightingResult {
  TagDecision decision = TagDecision::kNoFix;
  TagFix fix;
  double fit_at_fix = 0.0;
  double fit_at_estimate = 0.0;
};

struct ScanResult {
  bool updated = false;  // The filter ran a correction on this scan.
  double update_time_ms = 0.0;
  double cpu_ms = 0.0;  // This thread's CPU for the whole scan (filter, refinement, checks).
  double fit_at_estimate = 0.0;
  bool became_lost = false;
  bool became_doubtful = false;  // Tracking -> doubtful on this scan.
  bool degraded = false;         // Localizer::degraded() after this scan.
};

class Localizer {
 public:
  // The setup's grid, field and database must outlive the localizer.
  // Throws std::invalid_argument for a setup that does not Check().
  explicit Localizer(const LocalizerSetup& setup);

  ScanResult ProcessScan(double t, const Pose2& odom_from_base, const Scan& scan);
  TagSightingResult ProcessTags(double t, const Pose2& odom_from_base,
                                const std::vector<TagObservation>& tags);

  // Commands a live robot gives (amcl's topics and services). All act at the
  // last scan's time; before the first scan they replace the start-up mode.
  // initialpose: start tracking at a user's pose.
  void SetPose(const Pose2& map_from_base, const Eigen::Matrix3d& covariance);
  // global_localization: a uniform cloud, tracking once it converges.
  void StartGlobal();
  // Forget the estimate: uninitialized until a tag pair (or a command).
  void Reset();
  // request_nomotion_update: the next scan corrects even without motion.
  void RequestUpdate() { force_update_ = true; }
  // The share of the last scan's beams that fit the map at a pose (0 before
  // any scan): the gate's and the lost detector's measure.
  double FitAtLastScan(const Pose2& map_from_base) const;
  bool has_scan() const { return have_scan_; }

  LocalizerState state() const { return status_.state; }
  LostReason lost_reason() const { return status_.lost_reason; }
  DoubtReason doubt_reason() const { return status_.doubt_reason; }
  // Tracking or doubtful: an estimate that is followed scan by scan.
  bool following() const {
    return status_.state == LocalizerState::kTracking || status_.state == LocalizerState::kDoubtful;
  }
  InitSource init_source() const { return init_source_; }
  bool has_estimate() const { return !filter_.empty(); }
  // Pose at the last processed scan. With the refinement: the previous
  // estimate carried by the odometry and fused with the scan's refinement
  // by the information the scan gives (none along a corridor), restarted
  // from the filter whenever the two disagree; without: the best cluster.
  Pose2 estimate() const;
  // The best cluster at the last filter update moved by the odometry since.
  Pose2 filter_estimate() const;
  RefineStatus last_refine_status() const { return refine_status_; }
  // Of estimate(): the fused covariance with the refinement, else the cluster's.
  Eigen::Matrix3d estimate_covariance() const {
    return carried_.active() ? carried_.covariance() : cluster_covariance_;
  }
  // The estimate's position is less certain than degraded_sigma along some
  // direction: the scans no longer constrain it and the odometry carries it.
  bool degraded() const { return carried_.degraded(); }
  // How often the filter's best cluster jumped to a place that fit the scan
  // no better than the carried estimate, and was re-seeded there.
  int filter_reseeds() const { return reseeds_; }
  // The odometry's distance scale in use: odometry_scale, moved by what the
  // scans taught since (learn_odometry_scale), and the travel they taught it over.
  double odometry_scale() const { return odometry_.scale(); }
  double odometry_scale_travel_m() const { return odometry_.travel_m(); }
  // What the carried estimate's covariance grows by now: the odometry's noise
  // given (parameters, map folder), learnt from this run's scans
  // (learn_odometry_noise), or nav2's alphas while neither is known.
  using NoiseSource = LearntOdometry::NoiseSource;
  NoiseSource odometry_noise_source() const { return odometry_.noise_source(); }
  // In use unless kAlphas; and for kLearnt the calibrated travel it was first learnt at.
  const OdometryErrorParams& odometry_noise() const { return odometry_.error_model().params(); }
  double odometry_noise_learnt_at_m() const { return odometry_.noise_learnt_at_m(); }
  // The whole set (the paper's spread, with injected particles) and the
  // best cluster's share of the weight; lost detection reads the cluster.
  const ParticleSpread& spread() const { return spread_; }
  double best_cluster_weight() const { return cluster_weight_; }
  const ParticleFilter& filter() const { return filter_; }
  int particle_count() const { return static_cast<int>(filter_.particles().size()); }

 private:
  ScanResult Process(double t, const Pose2& odom_from_base, const Scan& scan);
  // Process's steps, in order.
  // The beams a scan gives at most max_beams of (0: all), in the laser's (or the parameters') range.
  BeamSelection Selection(int max_beams) const;
  ScanBeams TakeScan(const Pose2& odom_from_base, const Scan& scan);
  void StartAtFirstScan(const Pose2& odom_from_base);
  // Predict and correct once the robot moved update_min_d / _a (or asked).
  CloudShape UpdateFilterIfDue(const Pose2& odom_from_base, const ScanBeams& beams, ScanResult* result);
  void StartFromPose(const Pose2& map_from_base_at_update, const Eigen::Matrix3d& covariance, int count,
                     InitSource source);
  void StartUniform();
  // What a new cloud forgets of the old: its state, reasons and tracked estimate.
  void RestartWith(InitSource source, LocalizerState state);
  Eigen::Matrix3d InitialCovariance() const;
  void RefreshEstimate();
  void RefineEstimate();
  void ReseedFilterAt(const Pose2& map_from_base, const Eigen::Matrix3d& covariance);

  AmclParams params_;
  const DistanceField* field_;
  LaserSpec laser_;
  const tagdb::TagDatabase* database_;
  InitMode init_;
  TagFixOptions fix_options_;
  std::mt19937_64 rng_;
  ParticleFilter filter_;
  TrackingStatus status_;  // State, reasons and the run of scans that did not fit.
  InitSource init_source_ = InitSource::kNone;
  bool started_ = false;
  bool have_scan_ = false;
  bool force_update_ = true;
  Pose2 odom_at_update_;  // odom_from_base when the particles were last moved.
  Pose2 odom_at_scan_;
  // Every valid beam of the last scan, for the gate: selected from
  // last_scan_ when a tag fix or a caller asks, not on every scan.
  const ScanBeams& AllBeamsOfLastScan() const;
  Scan last_scan_;
  mutable std::optional<ScanBeams> last_scan_all_;
  BeamDirections directions_;  // The laser's, computed once.
  Pose2 cluster_mean_;
  Eigen::Matrix3d cluster_covariance_ = Eigen::Matrix3d::Identity();
  double cluster_weight_ = 0.0;
  double cluster_var_yaw_ = 0.0;
  ParticleSpread spread_;
  ScanRefiner refiner_;
  ScanBeams refine_beams_;
  // The estimate at the last scan and its covariance (refinement on).
  CarriedEstimate carried_;
  // The motion model's spread for the filter's prediction(s) since.
  Eigen::Matrix3d motion_covariance_ = Eigen::Matrix3d::Zero();
  int reseeds_ = 0;  // The last scan fit another place along a re-acquired direction as well.
  RefineStatus refine_status_ = RefineStatus::kTooFewPoints;
  // Everything above runs on the scaled odometry (the scale and the noise
  // the scans teach).
  LearntOdometry odometry_;
  bool tracked_restarted_ = false;  // Since the last scan: no segment spans it.
};

}  // namespace twintag::localization
