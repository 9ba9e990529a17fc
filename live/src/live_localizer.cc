#include "twintag/live/live_localizer.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "twintag/common/errors.h"
#include "twintag/common/files.h"

namespace twintag::live {

using localization::InitSource;
using localization::LocalizerEvent;
using localization::LostReason;
using localization::TagDecision;

std::string LiveOptions::Check() const {
  if (pose_file_min_fit > 1.0) return "pose_file_min_fit must be <= 1 (a share of beams)";
  if (!(pose_file_period_s > 0.0)) return "pose_file_period_s must be > 0";
  if (!(global_tag_max_age_s >= 0.0)) return "global_tag_max_age_s must be >= 0";
  if (!(global_tag_wait_s >= 0.0)) return "global_tag_wait_s must be >= 0";
  if (!(beam_grid_tolerance_rad > 0.0)) return "beam_grid_tolerance_rad must be > 0";
  return "";
}

LiveLocalizer::LiveLocalizer(const localization::LocalizerSetup& setup, const LiveOptions& options)
    : setup_(setup), options_(options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  if (const std::string why = setup.Check(); !why.empty()) throw std::invalid_argument(why);
  if (!options.pose_file.empty()) pose_file_outcome_ = PoseFileOutcome::kAbsent;
}

LiveLocalizer::~LiveLocalizer() = default;

void LiveLocalizer::AddOdometry(double t, const Pose2& odom_from_base) {
  if (stream_) {
    stream_->AddOdometry(t, odom_from_base);
    return;
  }
  if (!early_odometry_.empty() && t < early_odometry_.back().t) {
    throw InputError({"", 0, "odometry"},
                     "odometry at t=" + std::to_string(t) + " is older than the previous");
  }
  early_odometry_.push_back({t, odom_from_base});
  // Only the window the stream would keep.
  while (early_odometry_.size() > 2 &&
         early_odometry_[1].t <= t - localization::StreamingLocalizer::kOdometryWindowS) {
    early_odometry_.erase(early_odometry_.begin());
  }
}

std::string LiveLocalizer::CheckGeometry(const LaserSpec& laser, const Scan& scan) const {
  if (static_cast<int>(scan.ranges_m.size()) != laser.beams) {
    return "the scan has " + std::to_string(scan.ranges_m.size()) + " ranges for " +
           std::to_string(laser.beams) + " beams";
  }
  if (!stream_) return laser.Validate();
  const LaserSpec* first = &setup_.laser;  // The first scan's.
  const double tolerance = options_.beam_grid_tolerance_rad;
  if (laser.beams != first->beams || std::abs(laser.angle_min_rad - first->angle_min_rad) > tolerance ||
      std::abs(laser.angle_increment_rad - first->angle_increment_rad) > tolerance) {
    return "beam grid changed: " + std::to_string(laser.beams) + " beams from " +
           std::to_string(laser.angle_min_rad) + " rad, the first scan had " + std::to_string(first->beams) +
           " from " + std::to_string(first->angle_min_rad);
  }
  return "";
}

void LiveLocalizer::StartStream(const LaserSpec& laser) {
  setup_.laser = laser;
  setup_.init = localization::InitMode();  // Tags; commands and the pose file act on it below.
  stream_ = std::make_unique<localization::StreamingLocalizer>(setup_);
  for (const TimedPose2& o : early_odometry_) stream_->AddOdometry(o.t, o.pose);
  early_odometry_.clear();
  if (pending_pose_) {
    stream_->SetPose(pending_pose_->t, pending_pose_->map_from_base, pending_pose_->covariance);
    pending_pose_.reset();
  } else if (pending_global_) {
    stream_->StartGlobal();
  }
}

void LiveLocalizer::TryPoseFile() {
  if (options_.pose_file.empty()) return;
  if (!IsRegularFile(options_.pose_file)) {
    pose_file_outcome_ = PoseFileOutcome::kAbsent;
    return;
  }
  SavedPose saved;
  try {
    saved = ReadPoseFile(options_.pose_file);
  } catch (const InputError& e) {
    pose_file_outcome_ = PoseFileOutcome::kUnreadable;
    pose_file_message_ = e.what();
    return;
  }
  if (!saved.map.Matches(MapIdentity::Of(*setup_.grid))) {
    pose_file_outcome_ = PoseFileOutcome::kOtherMap;
    pose_file_message_ = "saved for a " + std::to_string(saved.map.width) + " x " +
                         std::to_string(saved.map.height) + " map, this one is " +
                         std::to_string(setup_.grid->width()) + " x " + std::to_string(setup_.grid->height());
    return;
  }
  const double min_fit =
      options_.pose_file_min_fit >= 0.0 ? options_.pose_file_min_fit : setup_.params.tags.gate_min_fit;
  const double fit = stream_->localizer().FitAtLastScan(saved.map_from_base);
  if (fit < min_fit) {
    pose_file_outcome_ = PoseFileOutcome::kRejectedByScan;
    pose_file_message_ =
        "the first scan fits the saved pose " + std::to_string(fit) + ", below " + std::to_string(min_fit);
    return;
  }
  // The robot has not moved since (it was off): the saved pose is at this scan.
  Eigen::Matrix3d covariance = saved.covariance;
  const double floor_xy = setup_.params.tags.tag_init_min_sigma_xy * setup_.params.tags.tag_init_min_sigma_xy;
  const double floor_yaw =
      setup_.params.tags.tag_init_min_sigma_yaw * setup_.params.tags.tag_init_min_sigma_yaw;
  covariance(0, 0) = std::max(covariance(0, 0), floor_xy);
  covariance(1, 1) = std::max(covariance(1, 1), floor_xy);
  covariance(2, 2) = std::max(covariance(2, 2), floor_yaw);
  stream_->SetPose(*last_scan_t_, saved.map_from_base, covariance);
  started_from_pose_file_ = true;
  pose_file_outcome_ = PoseFileOutcome::kUsed;
  pose_file_message_ = "fit " + std::to_string(fit);
}

void LiveLocalizer::MaybeSavePose(double t) {
  if (options_.pose_file.empty() || !stream_) return;
  const localization::Localizer& localizer = stream_->localizer();
  if (localizer.state() != LocalizerState::kTracking) return;
  if (last_pose_save_t_ && t - *last_pose_save_t_ < options_.pose_file_period_s) return;
  last_pose_save_t_ = t;
  WritePose(t);
}

bool LiveLocalizer::SavePose() {
  if (options_.pose_file.empty() || !stream_ || !last_scan_t_) return false;
  if (stream_->localizer().state() != LocalizerState::kTracking) return false;
  return WritePose(*last_scan_t_);
}

bool LiveLocalizer::WritePose(double t) {
  const localization::Localizer& localizer = stream_->localizer();
  SavedPose pose;
  pose.t = t;
  pose.map_from_base = localizer.estimate();
  pose.covariance = localizer.estimate_covariance();
  pose.map = MapIdentity::Of(*setup_.grid);
  try {
    WritePoseFile(options_.pose_file, pose);
    ++counters_.pose_file_writes;
    return true;
  } catch (const std::exception&) {
    ++counters_.pose_file_write_errors;  // A full disk must not stop the robot.
    return false;
  }
}

LiveScanOutput LiveLocalizer::AddScan(double t, const LaserSpec& laser, const Scan& scan) {
  LiveScanOutput out;
  ++counters_.scans;
  out.refusal = CheckGeometry(laser, scan);
  if (!out.refusal.empty()) {
    ++counters_.scans_refused;
    out.status = Status();
    return out;
  }
  const bool first = !stream_;
  if (first) {
    if (early_odometry_.empty()) {
      ++counters_.scans_refused;
      out.refusal = "no odometry before the first scan";
      out.status = Status();
      return out;
    }
    StartStream(laser);
  }
  out.accepted = true;
  const LocalizerState before = stream_->localizer().state();
  out.output = stream_->AddScan(t, scan);
  last_scan_t_ = t;
  if (first && pose_file_outcome_ == PoseFileOutcome::kAbsent) {
    if (stream_->localizer().init_source() != InitSource::kNone || pending_global_) {
      pose_file_outcome_ = PoseFileOutcome::kSuperseded;
    } else {
      TryPoseFile();
      if (started_from_pose_file_) out.output.events.push_back(LocalizerEvent::kInitialized);
    }
  }
  pending_global_ = false;
  if (global_deadline_ && stream_->localizer().state() != LocalizerState::kUninitialized) {
    global_deadline_.reset();
  } else if (global_deadline_ && t >= *global_deadline_) {
    global_deadline_.reset();
    stream_->StartGlobal();
  }
  const localization::Localizer& localizer = stream_->localizer();
  if (out.output.scan.updated) ++counters_.filter_updates;
  if (out.output.scan.became_lost) ++counters_.lost_events;
  if (before != localizer.state() && localizer.state() == LocalizerState::kTracking &&
      localizer.init_source() != InitSource::kPose) {
    started_from_pose_file_ = false;
  }
  out.odom_from_base = *stream_->OdometryAt(t);
  out.has_pose = localizer.has_estimate() && localizer.state() != LocalizerState::kUninitialized;
  if (out.has_pose) {
    out.output.has_pose = true;
    out.output.map_from_base = localizer.estimate();
    out.output.covariance = localizer.estimate_covariance();
    out.map_from_odom = out.output.map_from_base * out.odom_from_base.inverse();
    score_ = localizer.FitAtLastScan(out.output.map_from_base);
  } else {
    ++counters_.scans_without_pose;
    score_ = 0.0;
  }
  out.output.state = localizer.state();
  MaybeSavePose(t);
  out.status = Status();
  return out;
}

LiveTagOutput LiveLocalizer::AddTags(double t, const std::vector<localization::TagObservation>& tags) {
  LiveTagOutput out;
  ++counters_.tag_batches;
  if (setup_.database != nullptr) {
    for (const localization::TagObservation& o : tags) {
      if (setup_.database->Find(o.id) == nullptr) ++counters_.unknown_tag_sightings;
    }
  }
  if (!stream_) {
    out.status = Status();
    return out;
  }
  const bool was_global_wait = global_deadline_.has_value();
  out.output = stream_->AddTags(t, tags);
  const TagDecision decision = out.output.sighting.decision;
  if (out.output.sighting.fix.ok()) last_ok_sighting_ = TagSighting{t, tags};
  switch (decision) {
    case TagDecision::kNoFix:
      ++counters_.fixes_not_ok;
      break;
    case TagDecision::kInitialized:
    case TagDecision::kRelocalized:
    case TagDecision::kConfirmed:
      ++counters_.fixes_accepted;
      out.accepted = true;
      started_from_pose_file_ = false;
      if (was_global_wait) global_deadline_.reset();
      break;
    case TagDecision::kGateRejected:
    case TagDecision::kConflictRejected:
      ++counters_.fixes_rejected;
      break;
    case TagDecision::kNoScanYet:
      break;
  }
  out.status = Status();
  return out;
}

std::string LiveLocalizer::SetInitialPose(double t, const Pose2& map_from_base,
                                          const Eigen::Matrix3d& given_covariance) {
  if (!std::isfinite(t) || !std::isfinite(map_from_base.x) || !std::isfinite(map_from_base.y) ||
      !std::isfinite(map_from_base.yaw)) {
    return "the pose is not finite: refused";
  }
  std::string note;
  Eigen::Matrix3d covariance = given_covariance;
  if (!covariance.allFinite() || covariance.llt().info() != Eigen::Success) {
    covariance = Eigen::Vector3d(setup_.params.filter.initial_cov_xx, setup_.params.filter.initial_cov_yy,
                                 setup_.params.filter.initial_cov_aa)
                     .asDiagonal();
    note = "the covariance is not finite and positive definite: initial_cov_xx/yy/aa used";
  }
  global_deadline_.reset();
  pending_global_ = false;
  started_from_pose_file_ = false;
  if (!stream_) {
    pending_pose_ = PendingPose{t, map_from_base, covariance};
    return note;
  }
  stream_->SetPose(t, map_from_base, covariance);
  return note;
}

void LiveLocalizer::GlobalLocalization() {
  pending_pose_.reset();
  started_from_pose_file_ = false;
  if (!stream_) {
    // Before the first scan there is nothing to localize with: start global
    // at once, the tags can still overrule a cloud that has not converged.
    pending_global_ = true;
    return;
  }
  stream_->Reset();
  if (setup_.database != nullptr && last_ok_sighting_ && last_scan_t_ &&
      *last_scan_t_ - last_ok_sighting_->t <= options_.global_tag_max_age_s) {
    const localization::TagOutput tried = stream_->AddTags(last_ok_sighting_->t, last_ok_sighting_->tags);
    if (tried.sighting.decision == TagDecision::kInitialized) return;
  }
  if (setup_.database != nullptr && options_.global_tag_wait_s > 0.0 && last_scan_t_) {
    global_deadline_ = *last_scan_t_ + options_.global_tag_wait_s;
    return;
  }
  stream_->StartGlobal();
}

void LiveLocalizer::RequestNoMotionUpdate() {
  if (stream_) stream_->RequestUpdate();
}

LiveStatus LiveLocalizer::status() const { return Status(); }

LiveStatus LiveLocalizer::Status() const {
  LiveStatus status;
  if (!stream_) return status;
  const localization::Localizer& localizer = stream_->localizer();
  status.state = localizer.state();
  status.particles = localizer.has_estimate() ? localizer.particle_count() : 0;
  status.score = score_;
  if (localizer.has_estimate() && status.state != LocalizerState::kUninitialized) {
    status.degraded = localizer.degraded() && localizer.following();
    status.position_sigma_m = localization::PositionSigmas(localizer.estimate_covariance()).major;
  }
  switch (status.state) {
    case LocalizerState::kUninitialized:
      if (global_deadline_) {
        status.reason = StateReason::kGlobalWaitingForTags;
      } else if (localizer.init_source() == InitSource::kGlobal && localizer.has_estimate()) {
        status.reason = StateReason::kGlobalConverging;
      } else {
        status.reason =
            setup_.database != nullptr ? StateReason::kWaitingForTags : StateReason::kWaitingForPose;
      }
      break;
    case LocalizerState::kTracking:
      switch (localizer.init_source()) {
        case InitSource::kTags:
          status.reason = StateReason::kTrackingFromTags;
          break;
        case InitSource::kGlobal:
          status.reason = StateReason::kTrackingFromGlobal;
          break;
        default:
          status.reason =
              started_from_pose_file_ ? StateReason::kTrackingFromPoseFile : StateReason::kTrackingFromPose;
          break;
      }
      break;
    case LocalizerState::kDoubtful:
      status.reason = localizer.doubt_reason() == localization::DoubtReason::kScanFit
                          ? StateReason::kDoubtfulScanFit
                          : StateReason::kDoubtfulSigma;
      break;
    case LocalizerState::kLost:
      status.reason = localizer.lost_reason() == LostReason::kScanFit ? StateReason::kLostScanFit
                                                                      : StateReason::kLostSpread;
      break;
  }
  return status;
}

}  // namespace twintag::live
