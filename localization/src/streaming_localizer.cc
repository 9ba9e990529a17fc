#include "twintag/localization/streaming_localizer.h"

#include <algorithm>
#include <string>

#include "twintag/common/errors.h"

namespace twintag::localization {

void StreamingLocalizer::AddOdometry(double t, const Pose2& odom_from_base) {
  if (!odometry_.empty() && t < odometry_.back().t) {
    throw InputError({"", 0, "odometry"},
                     "odometry at t=" + std::to_string(t) +
                         " is older than the previous (t=" + std::to_string(odometry_.back().t) + ")");
  }
  odometry_.push_back({t, odom_from_base});
}

std::optional<Pose2> StreamingLocalizer::OdometryAt(double t, double* gap_s) const {
  if (gap_s != nullptr) *gap_s = 0.0;
  if (odometry_.size() == dead_) return std::nullopt;
  // The live samples are a suffix; bracketed as InterpolatePose does, so the
  // replay is bit-identical to interpolating the whole recording.
  const auto begin = odometry_.begin() + static_cast<long>(dead_);
  if (t > odometry_.back().t) {
    if (gap_s != nullptr) *gap_s = t - odometry_.back().t;
    return odometry_.back().pose;
  }
  if (t < begin->t) return begin->pose;
  const auto after = std::lower_bound(begin, odometry_.end(), t,
                                      [](const TimedPose2& p, double time) { return p.t < time; });
  if (after == begin) return after->pose;
  const auto before = after - 1;
  const double span = after->t - before->t;
  if (span <= 0.0) return after->pose;
  return Interpolate(before->pose, after->pose, (t - before->t) / span);
}

void StreamingLocalizer::Trim(double t) {
  // Keep one sample at or before t - window so interpolation there still works.
  while (dead_ + 1 < odometry_.size() && odometry_[dead_ + 1].t <= t - kOdometryWindowS) ++dead_;
  if (dead_ > 1024 && dead_ * 2 > odometry_.size()) {
    odometry_.erase(odometry_.begin(), odometry_.begin() + static_cast<long>(dead_));
    dead_ = 0;
  }
}

template <typename Output>
void StreamingLocalizer::Fill(double t, LocalizerState before, Output* out) const {
  out->t = t;
  out->state = localizer_.state();
  out->init_source = localizer_.init_source();
  out->has_pose = localizer_.has_estimate() && out->state != LocalizerState::kUninitialized;
  if (out->has_pose) {
    out->map_from_base = localizer_.estimate();
    out->covariance = localizer_.estimate_covariance();
    out->degraded = localizer_.degraded() && localizer_.following();
  }
  if (before == LocalizerState::kUninitialized && out->state == LocalizerState::kTracking) {
    out->events.push_back(LocalizerEvent::kInitialized);
  }
  if (before == LocalizerState::kLost && out->state == LocalizerState::kTracking &&
      out->init_source != InitSource::kTags) {
    out->events.push_back(LocalizerEvent::kRecovered);
  }
}

ScanOutput StreamingLocalizer::AddScan(double t, const Scan& scan) {
  double gap = 0.0;
  const std::optional<Pose2> odom = OdometryAt(t, &gap);
  if (!odom)
    throw InputError({"", 0, "odometry"}, "a scan at t=" + std::to_string(t) + " before any odometry");
  ScanOutput out = AddScan(t, scan, *odom);
  out.odometry_gap_s = gap;
  return out;
}

ScanOutput StreamingLocalizer::AddScan(double t, const Scan& scan, const Pose2& odom_from_base) {
  const LocalizerState before = localizer_.state();
  ScanOutput out;
  out.scan = localizer_.ProcessScan(t, odom_from_base, scan);
  odom_at_last_scan_ = odom_from_base;
  Fill(t, before, &out);
  if (out.scan.became_doubtful) out.events.push_back(LocalizerEvent::kBecameDoubtful);
  if (out.scan.became_lost) out.events.push_back(LocalizerEvent::kBecameLost);
  Trim(t);
  return out;
}

void StreamingLocalizer::SetPose(double t, const Pose2& map_from_base, const Eigen::Matrix3d& covariance) {
  Pose2 at_scan = map_from_base;
  if (odom_at_last_scan_) {
    if (const std::optional<Pose2> odom = OdometryAt(t))
      at_scan = map_from_base * (odom->inverse() * *odom_at_last_scan_);
  }
  localizer_.SetPose(at_scan, covariance);
}

TagOutput StreamingLocalizer::AddTags(double t, const std::vector<TagObservation>& tags) {
  double gap = 0.0;
  const std::optional<Pose2> odom = OdometryAt(t, &gap);
  TagOutput out;
  const LocalizerState before = localizer_.state();
  if (odom) out.sighting = localizer_.ProcessTags(t, *odom, tags);
  Fill(t, before, &out);
  out.odometry_gap_s = gap;
  switch (out.sighting.decision) {
    case TagDecision::kRelocalized:
      out.events.push_back(LocalizerEvent::kRelocalized);
      break;
    case TagDecision::kConfirmed:
      out.events.push_back(LocalizerEvent::kFixConfirmed);
      break;
    case TagDecision::kGateRejected:
    case TagDecision::kConflictRejected:
      out.events.push_back(LocalizerEvent::kFixRejected);
      break;
    case TagDecision::kInitialized:  // Re-start from lost: kInitialized came from the state change, or:
      if (before == LocalizerState::kLost) out.events.push_back(LocalizerEvent::kRelocalized);
      break;
    default:
      break;
  }
  Trim(t);
  return out;
}

}  // namespace twintag::localization
