#include "twintag/replay/run_recorder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace twintag::replay {

namespace fs = std::filesystem;
using localization::LocalizerState;
using localization::TagDecision;

RunRecorder::RunRecorder(const ReplayInputs& inputs, SnapshotOptions snapshots)
    : inputs_(inputs), snapshots_(std::move(snapshots)) {
  std::sort(snapshots_.times.begin(), snapshots_.times.end());
  if (snapshots_.every > 0 || !snapshots_.times.empty()) fs::create_directories(snapshots_.dir);
}

void RunRecorder::Started(double t) {
  if (counts_.first_fix_t) return;
  counts_.first_fix_t = t;
  counts_.time_to_first_fix_s = t - inputs_.dataset.scans.front().t;
}

void RunRecorder::Snapshot(const std::string& name, double t, const localization::Localizer& localizer) {
  WriteSnapshot((fs::path(snapshots_.dir) / name).string(), t, localizer.filter().particles());
}

void RunRecorder::OnScan(const ScanStep& step, const localization::Localizer& localizer) {
  const localization::ScanResult& r = step.output->scan;
  ++counts_.scans;
  scan_cpu_ms_.push_back(r.cpu_ms);
  if (r.updated) {
    ++counts_.updates;
    update_ms_.push_back(r.update_time_ms);
    if (snapshots_.every > 0 && counts_.updates % snapshots_.every == 0)
      Snapshot(SnapshotName(counts_.updates, step.index), step.t, localizer);
  }
  // Time snapshots come after this scan whether or not the filter moved (a
  // robot standing at a path point does not update).
  bool at_time = false;
  while (next_snapshot_time_ < snapshots_.times.size() && snapshots_.times[next_snapshot_time_] <= step.t) {
    at_time = true;
    ++next_snapshot_time_;
  }
  if (at_time) Snapshot(SnapshotName(-1, step.index), step.t, localizer);
  if (r.became_lost) ++counts_.lost_events;
  if (r.became_doubtful) ++counts_.doubtful_events;
  counts_.filter_reseeds = localizer.filter_reseeds();
  counts_.odometry_scale = localizer.odometry_scale();
  counts_.odometry_scale_travel_m = localizer.odometry_scale_travel_m();
  counts_.odometry_along_sigma =
      localizer.odometry_noise_source() == localization::Localizer::NoiseSource::kAlphas
          ? 0.0
          : localizer.odometry_noise().along_per_sqrt_m;
  if (step.StartedWithoutTags()) {
    ++counts_.initializations;
    Started(step.t);
  }
  counts_.peak_particles = std::max<double>(counts_.peak_particles, localizer.particle_count());

  DiagnosticsRow row;
  row.t = step.t;
  row.state = step.output->state;
  row.init_source = step.output->init_source;
  if (localizer.has_estimate()) {
    const localization::ParticleSpread& spread = localizer.spread();
    row.particles = static_cast<int>(localizer.particle_count());
    row.var_x = spread.var_x;
    row.var_y = spread.var_y;
    row.var_yaw = spread.var_yaw;
  }
  if (step.output->has_pose) {
    const localization::PositionSigma sigma = localization::PositionSigmas(step.output->covariance);
    row.sigma_major = sigma.major;
    row.sigma_minor = sigma.minor;
    row.degraded = step.output->degraded;
  }
  diagnostics_.push_back(row);
  if (step.output->has_pose) poses_.push_back({step.t, step.output->map_from_base});
}

void RunRecorder::OnImage(const ImageStep& step, const localization::Localizer& /*localizer*/) {
  ++counts_.images;
  if (!step.tags->readable) {
    ++counts_.images_unreadable;
    if (counts_.images_unreadable <= kMaxImageWarnings)
      warnings_.push_back("image does not decode: " + step.image->file);
    return;
  }
  counts_.detections += step.tags->detections;
  for (const localization::TagObservation& o : step.tags->observations) {
    if (inputs_.database->Find(o.id)) continue;
    ++counts_.unknown_tag_sightings;
    if (unknown_ids_.insert(o.id).second) {
      warnings_.push_back("tag " + std::to_string(o.id) + " is not in the tag database (first at " +
                          step.image->file + ")");
    }
  }
  if (!step.output) return;
  const localization::TagSightingResult& r = step.output->sighting;
  if (r.fix.method == localization::TagFixMethod::kNone) return;
  fixes_.push_back({step.image->t, r.fix.method, r.fix.status, r.decision, r.fix.map_from_base,
                    r.fix.tags_used, r.fit_at_fix, r.fix.reason});
  ++(r.fix.ok() ? counts_.fixes_ok : counts_.fixes_not_ok);
  switch (r.decision) {
    case TagDecision::kGateRejected:
      ++counts_.gate_rejections;
      break;
    case TagDecision::kConflictRejected:
      ++counts_.conflict_rejections;
      break;
    case TagDecision::kConfirmed:
      ++counts_.confirmations;
      break;
    case TagDecision::kInitialized:
      ++counts_.initializations;
      if (step.before == LocalizerState::kLost) ++counts_.relocalizations;
      Started(step.last_scan_t);
      break;
    case TagDecision::kRelocalized:
      ++counts_.relocalizations;
      break;
    default:
      break;
  }
}

namespace {

// Mean (summed in the order recorded), median and max of a non-empty series.
void Describe(const std::vector<double>& values, double* mean, double* median, double* max) {
  double sum = 0.0;
  for (double v : values) sum += v;
  *mean = sum / values.size();
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  *median = sorted[sorted.size() / 2];
  *max = sorted.back();
}

}  // namespace

RunCounts RunRecorder::Counts() const {
  RunCounts counts = counts_;
  if (!scan_cpu_ms_.empty())
    Describe(scan_cpu_ms_, &counts.scan_cpu_ms_mean, &counts.scan_cpu_ms_median, &counts.scan_cpu_ms_max);
  if (!update_ms_.empty())
    Describe(update_ms_, &counts.update_ms_mean, &counts.update_ms_median, &counts.update_ms_max);
  return counts;
}

}  // namespace twintag::replay
