#include "twintag/localization/localizer.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "twintag/common/cpu_clock.h"

namespace twintag::localization {
namespace {

// The carried estimate and the filter disagree beyond this squared
// Mahalanobis distance (3 dof, 99.9%): the filter has seen something the
// carried estimate has not (a converged cloud after a corridor, a kidnap).
constexpr double kRestartChi2 = 16.27;

const LocalizerSetup& Checked(const LocalizerSetup& setup) {
  if (const std::string why = setup.Check(); !why.empty()) throw std::invalid_argument(why);
  return setup;
}

}  // namespace

Localizer::Localizer(const LocalizerSetup& setup_in)
    : params_(Checked(setup_in).params),
      field_(setup_in.field),
      laser_(setup_in.laser),
      database_(setup_in.database),
      init_(setup_in.init),
      fix_options_(setup_in.fix),
      rng_(setup_in.seed),
      filter_(params_, setup_in.grid, field_,
              params_.sensor.laser_max_range > 0.0 ? params_.sensor.laser_max_range : laser_.range_max_m),
      refiner_(field_,
               [&] {
                 ScanRefinerOptions o;
                 o.sigma_m = params_.refine.refine_sigma;
                 o.point_sigma_m = params_.refine.refine_point_sigma;
                 return o;
               }()),
      carried_(params_.refine),
      odometry_(params_.motion) {
  directions_ = BeamDirections::Of(laser_);
}

Pose2 Localizer::filter_estimate() const {
  return cluster_mean_ * (odom_at_update_.inverse() * odom_at_scan_);
}

Pose2 Localizer::estimate() const { return carried_.active() ? *carried_.pose() : filter_estimate(); }

void Localizer::RefreshEstimate() {
  spread_ = filter_.Spread();
  const std::vector<Cluster> clusters = filter_.Clusters();
  if (!clusters.empty()) {
    cluster_mean_ = clusters.front().spread.mean;
    cluster_covariance_ = clusters.front().spread.covariance;
    cluster_weight_ = clusters.front().weight;
    cluster_var_yaw_ = clusters.front().spread.var_yaw;
  }
}

void Localizer::ReseedFilterAt(const Pose2& map_from_base, const Eigen::Matrix3d& covariance) {
  Eigen::Matrix3d spread = covariance;
  spread(0, 0) += params_.tags.tag_init_min_sigma_xy * params_.tags.tag_init_min_sigma_xy;
  spread(1, 1) += params_.tags.tag_init_min_sigma_xy * params_.tags.tag_init_min_sigma_xy;
  spread(2, 2) += params_.tags.tag_init_min_sigma_yaw * params_.tags.tag_init_min_sigma_yaw;
  filter_.InitGaussian(map_from_base, spread, particle_count(), &rng_);
  odom_at_update_ = odom_at_scan_;
  ++reseeds_;
  RefreshEstimate();
}

void Localizer::RefineEstimate() {
  const Eigen::Matrix3d motion = motion_covariance_;
  motion_covariance_.setZero();
  if (!params_.refine.refine_estimate || filter_.empty()) {
    carried_.Forget();
    tracked_restarted_ = true;
    return;
  }
  const Pose2 from_filter = filter_estimate();
  if (carried_.active()) {
    carried_.Carry(odom_at_scan_, odometry_, motion);
    const Eigen::Vector3d d = PoseDifference(from_filter, *carried_.pose());
    const Eigen::Matrix3d both = carried_.covariance() + cluster_covariance_;
    if (!(d.dot(both.ldlt().solve(d)) <= kRestartChi2)) {
      // The two disagree. The filter wins only where its pose fits the scan
      // clearly better (or the carried one has stopped fitting); otherwise its
      // best cluster has jumped to a look-alike place (random injection in a
      // hall of identical rows) and is re-seeded at the carried estimate.
      const double fit_tracked = FitAtLastScan(*carried_.pose());
      const double fit_filter = FitAtLastScan(from_filter);
      if (fit_filter > fit_tracked + params_.tags.gate_fit_margin ||
          fit_tracked < params_.tags.gate_min_fit) {
        carried_.Forget();
        tracked_restarted_ = true;
      } else {
        ReseedFilterAt(*carried_.pose(), carried_.covariance());
      }
    }
  }
  if (!carried_.active()) carried_.StartAt(from_filter, cluster_covariance_);
  carried_.SetOdometryAtScan(odom_at_scan_);
  const RefineSummary r = refiner_.Refine(refine_beams_, *carried_.pose());
  refine_status_ = r.status;
  if (r.status == RefineStatus::kOk || r.status == RefineStatus::kNoImprovement) {
    carried_.TakeConstrained(r.map_from_base, r.information, refiner_, refine_beams_);
  }
  carried_.EndScan();
}

void Localizer::StartFromPose(const Pose2& pose, const Eigen::Matrix3d& covariance, int count,
                              InitSource source) {
  filter_.InitGaussian(pose, covariance, count, &rng_);
  filter_.set_min_particles(source == InitSource::kTags ? std::min(params_.filter.min_particles, count)
                                                        : params_.filter.min_particles);
  // Tags and a user's pose both start tracking (nav2 trusts an initial pose
  // too); a wide cloud is then not lost while the scan fits.
  RestartWith(source, LocalizerState::kTracking);
  RefreshEstimate();
  RefineEstimate();
}

void Localizer::RestartWith(InitSource source, LocalizerState state) {
  odom_at_update_ = odom_at_scan_;
  init_source_ = source;
  status_.state = state;
  status_.lost_reason = LostReason::kNone;
  status_.doubt_reason = DoubtReason::kNone;
  status_.low_fit_scans = 0;
  force_update_ = true;
  carried_.Forget();
  tracked_restarted_ = true;
}

Eigen::Matrix3d Localizer::InitialCovariance() const {
  if (init_.covariance) return *init_.covariance;
  return Eigen::Vector3d(params_.filter.initial_cov_xx, params_.filter.initial_cov_yy,
                         params_.filter.initial_cov_aa)
      .asDiagonal();
}

void Localizer::SetPose(const Pose2& map_from_base, const Eigen::Matrix3d& covariance) {
  if (!started_) {
    init_.kind = InitMode::Kind::kPose;
    init_.pose = map_from_base;
    init_.covariance = covariance;
    return;
  }
  StartFromPose(map_from_base, covariance, params_.filter.max_particles, InitSource::kPose);
}

void Localizer::StartGlobal() {
  if (!started_) {
    init_.kind = InitMode::Kind::kGlobal;
    return;
  }
  StartUniform();
}

void Localizer::StartUniform() {
  filter_.InitUniform(params_.filter.max_particles, &rng_);
  filter_.set_min_particles(params_.filter.min_particles);
  RestartWith(InitSource::kGlobal, LocalizerState::kUninitialized);
  RefreshEstimate();
}

void Localizer::Reset() {
  filter_.Clear();
  status_.state = LocalizerState::kUninitialized;
  init_source_ = InitSource::kNone;
  status_.lost_reason = LostReason::kNone;
  status_.doubt_reason = DoubtReason::kNone;
  status_.low_fit_scans = 0;
  carried_.Forget();
  tracked_restarted_ = true;
  if (!started_) init_ = InitMode();
}

double Localizer::FitAtLastScan(const Pose2& map_from_base) const {
  if (!have_scan_) return 0.0;
  return ScanFit(*field_, AllBeamsOfLastScan(), map_from_base, params_.tags.gate_hit_distance);
}

ScanResult Localizer::ProcessScan(double t, const Pose2& raw_odom_from_base, const Scan& scan) {
  const double cpu_start = ThreadCpuSeconds();
  const Pose2 odom_from_base = odometry_.Scaled(raw_odom_from_base);
  tracked_restarted_ = false;
  ScanResult result = Process(t, odom_from_base, scan);
  // A step to learn the scale from: the estimate was carried from the last
  // scan and this scan fixed it in every direction.
  const bool fixed =
      carried_.active() && !tracked_restarted_ && following() &&
      (refine_status_ == RefineStatus::kOk || refine_status_ == RefineStatus::kNoImprovement) &&
      carried_.free_directions().trace() < 0.5;
  odometry_.AddScan(raw_odom_from_base, carried_.pose(), fixed);
  result.cpu_ms = 1e3 * (ThreadCpuSeconds() - cpu_start);
  return result;
}

ScanResult Localizer::Process(double t, const Pose2& odom_from_base, const Scan& scan) {
  (void)t;
  ScanResult result;
  const ScanBeams beams = TakeScan(odom_from_base, scan);
  StartAtFirstScan(odom_from_base);
  if (filter_.empty()) return result;
  // Too few beams to say anything (an outage, a blinded sensor): odometry only.
  const bool usable = beams.end_in_base.size() >= 5;
  const CloudShape cloud = usable ? UpdateFilterIfDue(odom_from_base, beams, &result) : CloudShape();
  RefineEstimate();
  result.degraded = degraded();
  if (!usable) return result;  // An outage says nothing about being lost.
  // The scan fit is watched on every scan, moving or not: a robot picked up
  // and put down while standing still gives no odometry to trigger an update.
  result.fit_at_estimate = ScanFit(*field_, beams, estimate(), params_.tags.gate_hit_distance);
  ScanEvidence evidence;
  evidence.updated = result.updated;
  evidence.cloud = cloud;
  evidence.fit = result.fit_at_estimate;
  evidence.position_sigma_m = PositionSigmas(estimate_covariance()).major;
  evidence.started_from_tags = init_source_ == InitSource::kTags;
  evidence.lidar_relocalizes = params_.recovery.lidar_relocalization || database_ == nullptr;
  const StateChange change = StepState(evidence, params_.recovery, params_.tags.gate_min_fit, &status_);
  result.became_lost = change.became_lost;
  result.became_doubtful = change.became_doubtful;
  return result;
}

BeamSelection Localizer::Selection(int max_beams) const {
  return {max_beams,
          params_.sensor.laser_min_range > 0.0 ? params_.sensor.laser_min_range : laser_.range_min_m,
          params_.sensor.laser_max_range > 0.0 ? params_.sensor.laser_max_range : laser_.range_max_m};
}

ScanBeams Localizer::TakeScan(const Pose2& odom_from_base, const Scan& scan) {
  ScanBeams beams = SelectBeams(scan, laser_, Selection(params_.sensor.max_beams), &directions_);
  last_scan_ = scan;
  last_scan_all_.reset();
  odom_at_scan_ = odom_from_base;
  have_scan_ = true;
  if (params_.refine.refine_estimate)
    refine_beams_ = SelectBeams(scan, laser_, Selection(params_.refine.refine_max_beams), &directions_);
  return beams;
}

const ScanBeams& Localizer::AllBeamsOfLastScan() const {
  if (!last_scan_all_) last_scan_all_ = SelectBeams(last_scan_, laser_, Selection(0), &directions_);
  return *last_scan_all_;
}

void Localizer::StartAtFirstScan(const Pose2& odom_from_base) {
  if (started_) return;
  started_ = true;
  odom_at_update_ = odom_from_base;
  if (init_.kind == InitMode::Kind::kGlobal) {
    StartUniform();
  } else if (init_.kind == InitMode::Kind::kPose) {
    StartFromPose(init_.pose, InitialCovariance(), params_.filter.max_particles, InitSource::kPose);
  }
}

CloudShape Localizer::UpdateFilterIfDue(const Pose2& odom_from_base, const ScanBeams& beams,
                                        ScanResult* result) {
  const Pose2 delta = odom_at_update_.inverse() * odom_from_base;
  const bool moved = std::hypot(delta.x, delta.y) >= params_.filter.update_min_d ||
                     std::abs(NormalizeAngle(delta.yaw)) >= params_.filter.update_min_a;
  if (!moved && !force_update_) return {};
  const auto start = std::chrono::steady_clock::now();
  if (carried_.active())
    motion_covariance_ += filter_.motion().Covariance(odom_at_update_, odom_from_base, carried_.pose()->yaw);
  filter_.Predict(odom_at_update_, odom_from_base, &rng_);
  odom_at_update_ = odom_from_base;
  filter_.Correct(beams, &rng_);
  RefreshEstimate();
  result->update_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result->updated = true;
  force_update_ = false;
  // The best cluster, not the whole set: a handful of injected particles
  // across the map would otherwise read as a lost robot.
  const double cluster_var_xy = cluster_covariance_(0, 0) + cluster_covariance_(1, 1);
  CloudShape cloud;
  cloud.wide = cluster_var_xy > params_.recovery.lost_var_xy ||
               cluster_var_yaw_ > params_.recovery.lost_var_yaw ||
               cluster_weight_ < params_.recovery.lost_cluster_weight;
  cloud.tight = cluster_var_xy < params_.recovery.converged_var_xy &&
                cluster_var_yaw_ < params_.recovery.converged_var_yaw &&
                cluster_weight_ >= params_.recovery.converged_cluster_weight;
  return cloud;
}

TagSightingResult Localizer::ProcessTags(double t, const Pose2& raw_odom_from_base,
                                         const std::vector<TagObservation>& tags) {
  (void)t;
  const Pose2 odom_from_base = odometry_.Scaled(raw_odom_from_base);
  TagSightingResult result;
  if (database_ == nullptr) return result;
  result.fix = BestTagFix(tags, *database_, fix_options_);
  if (!result.fix.ok()) return result;
  if (!have_scan_) {
    result.decision = TagDecision::kNoScanYet;
    return result;
  }
  // The fix at the last scan's time, by the odometry between the two.
  const Pose2 fix_at_scan = result.fix.map_from_base * (odom_from_base.inverse() * odom_at_scan_);
  result.fit_at_fix = ScanFit(*field_, AllBeamsOfLastScan(), fix_at_scan, params_.tags.gate_hit_distance);
  if (result.fit_at_fix < params_.tags.gate_min_fit) {
    result.decision = TagDecision::kGateRejected;
    return result;
  }
  // Polish the tag pose on the same scan: the tags place the robot, the
  // LiDAR removes the depth error of far tags.
  Pose2 start = fix_at_scan;
  if (params_.refine.refine_estimate) {
    const RefineSummary polished = refiner_.Refine(refine_beams_, fix_at_scan);
    if (polished.status == RefineStatus::kOk) start = polished.map_from_base;
  }
  Eigen::Matrix3d covariance = result.fix.covariance;
  covariance(0, 0) += params_.tags.tag_init_min_sigma_xy * params_.tags.tag_init_min_sigma_xy;
  covariance(1, 1) += params_.tags.tag_init_min_sigma_xy * params_.tags.tag_init_min_sigma_xy;
  covariance(2, 2) += params_.tags.tag_init_min_sigma_yaw * params_.tags.tag_init_min_sigma_yaw;
  if (filter_.empty() || !following()) {
    StartFromPose(start, covariance, params_.tags.tag_init_particles, InitSource::kTags);
    result.decision = TagDecision::kInitialized;
    return result;
  }
  const Pose2 current = estimate();
  result.fit_at_estimate = ScanFit(*field_, AllBeamsOfLastScan(), current, params_.tags.gate_hit_distance);
  const Pose2 difference = current.inverse() * fix_at_scan;
  const bool agrees = std::hypot(difference.x, difference.y) < params_.tags.tag_conflict_distance &&
                      std::abs(difference.yaw) < params_.tags.tag_conflict_yaw;
  if (agrees) {
    // Fuse at the particles' own time (the last filter update).
    const Pose2 fix_at_update = result.fix.map_from_base * (odom_from_base.inverse() * odom_at_update_);
    filter_.FusePose(fix_at_update, covariance, &rng_);
    RefreshEstimate();
    if (carried_.active()) {
      carried_.Fuse(fix_at_scan, covariance.ldlt().solve(Eigen::Matrix3d::Identity()));
      carried_.EndScan();
    }
    result.decision = TagDecision::kConfirmed;
    return result;
  }
  // A doubtful estimate does not argue with tags the scan fits.
  if (status_.state == LocalizerState::kDoubtful ||
      result.fit_at_fix >= result.fit_at_estimate - params_.tags.gate_fit_margin) {
    StartFromPose(start, covariance, params_.tags.tag_init_particles, InitSource::kTags);
    result.decision = TagDecision::kRelocalized;
    return result;
  }
  result.decision = TagDecision::kConflictRejected;
  return result;
}

}  // namespace twintag::localization
