#include "twintag/localization/localize_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"
#include "twintag/common/dataset.h"
#include "twintag/common/files.h"
#include "twintag/common/progress.h"
#include "twintag/localization/ate.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/streaming_localizer.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/mapping/map_io.h"
#include "twintag/tagdb/image_detection.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {
namespace fs = std::filesystem;

std::string LocalizeOptions::Check() const {
  if (dataset_dir.empty()) return "a dataset folder is required";
  if (map_yaml.empty()) return "--map is required";
  if (out_dir.empty()) return "--out is required";
  if (snapshot_every < 0) return "--snapshots every:N needs N >= 1";
  if (threads < 0) return "--threads must be >= 0";
  if (const std::string why = detector.Check(); !why.empty()) return "detector: " + why;
  if (const std::string why = fix.Check(); !why.empty()) return "tag fix: " + why;
  return "";
}

namespace {

struct ImageTags {
  bool readable = true;
  int detections = 0;
  std::vector<TagObservation> observations;
};

std::vector<ImageTags> DetectAll(const Dataset& dataset, const tagdb::TagDatabase& database,
                                 const LocalizeOptions& options) {
  const std::vector<tagdb::ImageDetections> found =
      tagdb::DetectInImages(dataset, options.detector, options.threads, options.progress);
  const double default_size = dataset.info.tags ? dataset.info.tags->size_m : 0.16;
  std::vector<ImageTags> out(found.size());
  for (size_t i = 0; i < found.size(); ++i) {
    out[i].readable = found[i].readable;
    out[i].detections = static_cast<int>(found[i].detections.size());
    out[i].observations =
        MeasureTags(found[i].detections, *dataset.camera, dataset.info.camera->base_from_camera, database,
                    default_size, options.measurement);
  }
  return out;
}

std::vector<std::pair<double, double>> ReadKidnaps(const std::string& path) {
  std::vector<std::pair<double, double>> out;
  if (!IsRegularFile(path)) return out;
  CsvReader reader(path, {"t_start", "t_end"});
  while (reader.Next()) {
    const double a = reader.Timestamp(0);
    const double b = reader.Double(1);
    out.emplace_back(a, b);
  }
  return out;
}

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

}  // namespace

const char* ScoringStatusName(ScoringStatus status) {
  switch (status) {
    case ScoringStatus::kScored:
      return "scored";
    case ScoringStatus::kNoTruth:
      return "no_truth";
    case ScoringStatus::kSkipped:
      return "skipped";
  }
  return "?";
}

LocalizeSummary RunLocalization(const LocalizeOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  const auto wall_start = std::chrono::steady_clock::now();
  AmclParams params = options.params_path.empty() ? AmclParams() : ReadAmclParams(options.params_path);
  const Dataset dataset = Dataset::Load(options.dataset_dir);
  if (dataset.scans.empty())
    throw InputError({dataset.PathOf("scans.csv"), 0, ""}, "the dataset has no scan");
  if (dataset.odometry.empty())
    throw InputError({dataset.PathOf("odom.csv"), 0, ""}, "the dataset has no odometry");
  if (!params.robot_model_type_given) {
    params.robot_model_type =
        dataset.info.drive == DriveType::kOmni ? RobotModelType::kOmni : RobotModelType::kDifferential;
  }
  const mapping::OccupancyGrid grid = mapping::ReadMap(options.map_yaml);
  const DistanceField field = DistanceField::Build(grid, params.laser_likelihood_max_dist);

  LocalizeSummary summary;
  std::optional<tagdb::TagDatabase> database;
  if (!options.tagdb_path.empty()) {
    database = tagdb::ReadTagDatabase(options.tagdb_path);
    if (dataset.info.tags && dataset.info.tags->family != database->family) {
      throw InputError({options.tagdb_path, 0, "family"}, "the tag database is for " + database->family +
                                                              " but the dataset's tags are " +
                                                              dataset.info.tags->family);
    }
    if (!dataset.camera)
      summary.warnings.push_back("the dataset has no camera: the tag database is not used");
  }
  const bool tags_available = database.has_value() && dataset.camera.has_value();
  if (options.init.kind == InitMode::Kind::kTags && !tags_available) {
    throw InputError(
        {}, "--init tags needs --tagdb and a dataset with a camera (use --init global or pose:X,Y,YAW)");
  }
  tagdb::DetectorOptions detector_options = options.detector;
  if (dataset.info.tags) detector_options.family = dataset.info.tags->family;
  LocalizeOptions effective = options;
  effective.detector = detector_options;
  const std::vector<ImageTags> image_tags =
      tags_available ? DetectAll(dataset, *database, effective) : std::vector<ImageTags>();

  std::vector<TimedPose2> odometry;
  odometry.reserve(dataset.odometry.size());
  for (const OdomSample& s : dataset.odometry) odometry.push_back({s.t, s.odom_from_base});
  std::optional<std::vector<TimedPose2>> truth;
  if (dataset.groundtruth) truth = ToPose2(*dataset.groundtruth);
  std::vector<std::pair<double, double>> kidnap_times;
  std::string unreadable_truth = dataset.groundtruth_error;
  try {
    kidnap_times = ReadKidnaps(dataset.PathOf("truth/kidnaps.csv"));
  } catch (const InputError& e) {
    unreadable_truth = e.what();
  }
  if (!unreadable_truth.empty()) {
    truth.reset();
    kidnap_times.clear();
    summary.scoring = ScoringStatus::kSkipped;
    summary.scoring_skipped_reason = unreadable_truth;
    summary.warnings.push_back("scoring skipped, unreadable truth: " + unreadable_truth);
  }
  if (truth && options.align_truth_to_map) {
    const std::string trajectory_path =
        (fs::path(options.map_yaml).parent_path() / "trajectory.tum").string();
    if (!IsRegularFile(trajectory_path)) {
      throw InputError({trajectory_path, 0, ""}, "--align-truth needs the map folder's trajectory.tum");
    }
    const AteResult fit = ComputeAte(*truth, ToPose2(ReadTum(trajectory_path)), AteAlignment::kSe2);
    const Pose2 map_from_truth = fit.truth_from_estimate.inverse();
    for (TimedPose2& p : *truth) p.pose = map_from_truth * p.pose;
    summary.map_from_truth = map_from_truth;
  }
  summary.has_truth = truth.has_value();
  if (truth) summary.scoring = ScoringStatus::kScored;
  for (const auto& [a, b] : kidnap_times) summary.kidnaps.push_back({a, b, {}, {}, {}});

  StreamingLocalizer stream(params, params.robot_model_type, &grid, &field, dataset.info.laser,
                            tags_available ? &*database : nullptr, options.init, options.fix, options.seed);
  // A recording is replayed as the robot would stream it; its odometry is
  // all known up front.
  for (const TimedPose2& o : odometry) stream.AddOdometry(o.t, o.pose);
  const Localizer& localizer = stream.localizer();

  AtomicDirectory out(options.out_dir, options.overwrite);
  const fs::path staging = out.staging_path();
  std::vector<double> snapshot_times = options.snapshot_times;
  std::sort(snapshot_times.begin(), snapshot_times.end());
  size_t next_snapshot = 0;
  if (options.snapshot_every > 0 || !snapshot_times.empty()) fs::create_directories(staging / "snapshots");
  AtomicFile diagnostics((staging / "diagnostics.csv").string());
  diagnostics.stream() << "t,particles,var_x,var_y,var_yaw,state,init_source\n";
  AtomicFile fixes((staging / "tag_fixes.csv").string());
  fixes.stream() << "t,method,status,decision,x,y,yaw,tags,fit,reason\n";
  std::vector<TimedPose2> poses;
  std::vector<TimedPose2> tracked_poses;  // State tracking: what ATE scores.
  std::vector<double> update_ms;
  std::set<int> unknown_ids;

  const size_t n_scans = dataset.scans.size();
  const size_t n_images = image_tags.size();
  size_t si = 0, ii = 0;
  Progress progress("localizing", static_cast<long>(n_scans), options.progress);
  bool first_fix_scored = false;
  const auto score_first_fix = [&](double t) {
    if (!summary.first_fix_t) {
      summary.first_fix_t = t;
      summary.time_to_first_fix_s = t - dataset.scans.front().t;
    }
    if (truth && !first_fix_scored) {
      if (const std::optional<Pose2> gt = InterpolatePose(*truth, t)) {
        const Pose2 e = localizer.estimate();
        summary.first_fix_error_m = std::hypot(e.x - gt->x, e.y - gt->y);
        summary.first_fix_error_deg = std::abs(NormalizeAngle(e.yaw - gt->yaw)) * 180.0 / kPi;
        first_fix_scored = true;
      }
    }
  };
  const auto write_snapshot = [&](const char* name, double t) {
    WriteFileAtomically((staging / "snapshots" / name).string(), [&](std::ostream& s) {
      s << "# t=" << Fixed(t, 6) << "\nx,y,yaw,weight\n";
      for (const Particle& p : localizer.filter().particles()) {
        s << Fixed(p.map_from_base.x, 4) << ',' << Fixed(p.map_from_base.y, 4) << ','
          << Fixed(p.map_from_base.yaw, 4) << ',' << p.weight << '\n';
      }
    });
  };
  double last_scan_t = dataset.scans.front().t;
  while (si < n_scans || ii < n_images) {
    const bool take_scan = ii >= n_images || (si < n_scans && dataset.scans[si].t <= dataset.images[ii].t);
    if (take_scan) {
      const Scan& scan = dataset.scans[si];
      const LocalizerState before = localizer.state();
      const ScanResult r =
          dataset.scan_odometry
              ? stream.AddScan(scan.t, scan, (*dataset.scan_odometry)[si].odom_from_base).scan
              : stream.AddScan(scan.t, scan).scan;
      ++summary.scans;
      if (r.updated) {
        ++summary.updates;
        update_ms.push_back(r.update_time_ms);
        if (options.snapshot_every > 0 && summary.updates % options.snapshot_every == 0) {
          char name[64];
          std::snprintf(name, sizeof(name), "update_%06d.csv", summary.updates);
          write_snapshot(name, scan.t);
        }
      }
      // Time snapshots come after this scan whether or not the filter moved
      // (a robot standing at a path point does not update).
      bool at_time = false;
      while (next_snapshot < snapshot_times.size() && snapshot_times[next_snapshot] <= scan.t) {
        at_time = true;
        ++next_snapshot;
      }
      if (at_time) {
        char name[64];
        std::snprintf(name, sizeof(name), "at_%06zu.csv", si);
        write_snapshot(name, scan.t);
      }
      if (r.became_lost) {
        ++summary.lost_events;
        for (KidnapOutcome& k : summary.kidnaps) {
          if (!k.detected_t && scan.t >= k.t_start) k.detected_t = scan.t;
        }
      }
      const LocalizerState state = localizer.state();
      if (state == LocalizerState::kTracking && before == LocalizerState::kUninitialized &&
          localizer.init_source() != InitSource::kTags) {
        ++summary.initializations;
        score_first_fix(scan.t);
      }
      summary.peak_particles = std::max<double>(summary.peak_particles, localizer.particle_count());
      const ParticleSpread& spread = localizer.spread();
      const bool has_pose = localizer.has_estimate() && state != LocalizerState::kUninitialized;
      diagnostics.stream() << Fixed(scan.t, 6) << ','
                           << (localizer.has_estimate() ? localizer.particle_count() : 0) << ','
                           << Fixed(has_pose || localizer.has_estimate() ? spread.var_x : 0.0, 6) << ','
                           << Fixed(localizer.has_estimate() ? spread.var_y : 0.0, 6) << ','
                           << Fixed(localizer.has_estimate() ? spread.var_yaw : 0.0, 6) << ','
                           << LocalizerStateName(state) << ',' << InitSourceName(localizer.init_source())
                           << '\n';
      if (has_pose) {
        const Pose2 e = localizer.estimate();
        poses.push_back({scan.t, e});
        if (state == LocalizerState::kTracking) tracked_poses.push_back({scan.t, e});
        const double dt = si + 1 < n_scans ? dataset.scans[si + 1].t - scan.t : scan.t - last_scan_t;
        if (truth) {
          if (const std::optional<Pose2> gt = InterpolatePose(*truth, scan.t)) {
            const double err = std::hypot(e.x - gt->x, e.y - gt->y);
            if (state == LocalizerState::kTracking) {
              summary.tracking_s += dt;
              if (err > 0.5) summary.confidently_wrong_s += dt;
              for (KidnapOutcome& k : summary.kidnaps) {
                if (!k.recovered_t && scan.t >= k.t_end && err < 0.2) k.recovered_t = scan.t;
              }
            }
          }
        }
      }
      last_scan_t = scan.t;
      ++si;
      if (si % 256 == 0) progress.Update(static_cast<long>(si));
    } else {
      const ImageRecord& image = dataset.images[ii];
      const ImageTags& tags = image_tags[ii];
      ++ii;
      ++summary.images;
      if (!tags.readable) {
        ++summary.images_unreadable;
        if (summary.images_unreadable <= 5)
          summary.warnings.push_back("image does not decode: " + image.file);
        continue;
      }
      summary.detections += tags.detections;
      for (const TagObservation& o : tags.observations) {
        if (!database->Find(o.id)) {
          ++summary.unknown_tag_sightings;
          if (unknown_ids.insert(o.id).second) {
            summary.warnings.push_back("tag " + std::to_string(o.id) +
                                       " is not in the tag database (first at " + image.file + ")");
          }
        }
      }
      if (tags.observations.empty()) continue;
      const LocalizerState before = localizer.state();
      const TagSightingResult r = stream.AddTags(image.t, tags.observations).sighting;
      // The single-tag baseline for every known tag, for the experiments.
      for (const TagObservation& o : tags.observations) {
        const TagFix single = SingleTagFix(o, *database);
        if (!single.ok()) continue;
        fixes.stream() << Fixed(image.t, 6) << ",single,ok,baseline," << Fixed(single.map_from_base.x, 5)
                       << ',' << Fixed(single.map_from_base.y, 5) << ',' << Fixed(single.map_from_base.yaw, 6)
                       << ',' << o.id << ",,\n";
      }
      // With three or more known tags, every pair alone too: the multi-tag
      // experiment compares the least-squares fit with each of them.
      std::vector<const TagObservation*> known;
      for (const TagObservation& o : tags.observations)
        if (database->Find(o.id)) known.push_back(&o);
      for (size_t a = 0; known.size() >= 3 && a < known.size(); ++a) {
        for (size_t b = a + 1; b < known.size(); ++b) {
          const TagFix pair = DualTagFix(*known[a], *known[b], *database, options.fix);
          if (!pair.ok()) continue;
          fixes.stream() << Fixed(image.t, 6) << ",dual,ok,baseline," << Fixed(pair.map_from_base.x, 5) << ','
                         << Fixed(pair.map_from_base.y, 5) << ',' << Fixed(pair.map_from_base.yaw, 6) << ','
                         << known[a]->id << ' ' << known[b]->id << ",,\n";
        }
      }
      if (r.fix.method == TagFixMethod::kNone) continue;
      std::string ids;
      for (int id : r.fix.tags_used) ids += (ids.empty() ? "" : " ") + std::to_string(id);
      std::string reason = r.fix.reason;
      std::replace(reason.begin(), reason.end(), ',', ';');
      fixes.stream() << Fixed(image.t, 6) << ',' << TagFixMethodName(r.fix.method) << ','
                     << TagFixStatusName(r.fix.status) << ',' << TagDecisionName(r.decision) << ','
                     << Fixed(r.fix.map_from_base.x, 5) << ',' << Fixed(r.fix.map_from_base.y, 5) << ','
                     << Fixed(r.fix.map_from_base.yaw, 6) << ',' << ids << ',' << Fixed(r.fit_at_fix, 3)
                     << ',' << reason << '\n';
      if (r.fix.ok()) {
        ++summary.fixes_ok;
        for (KidnapOutcome& k : summary.kidnaps) {
          if (!k.next_fix_t && image.t >= k.t_end) k.next_fix_t = image.t;
        }
      } else {
        ++summary.fixes_not_ok;
      }
      switch (r.decision) {
        case TagDecision::kGateRejected:
          ++summary.gate_rejections;
          break;
        case TagDecision::kConflictRejected:
          ++summary.conflict_rejections;
          break;
        case TagDecision::kConfirmed:
          ++summary.confirmations;
          break;
        case TagDecision::kInitialized:
          ++summary.initializations;
          if (before == LocalizerState::kLost) ++summary.relocalizations;
          score_first_fix(last_scan_t);
          break;
        case TagDecision::kRelocalized:
          ++summary.relocalizations;
          for (KidnapOutcome& k : summary.kidnaps) {
            if (!k.detected_t && image.t >= k.t_start) k.detected_t = image.t;
          }
          break;
        default:
          break;
      }
    }
  }
  progress.Update(static_cast<long>(n_scans));
  progress.Finish();

  if (!update_ms.empty()) {
    double sum = 0.0;
    for (double v : update_ms) sum += v;
    summary.update_ms_mean = sum / update_ms.size();
    std::vector<double> sorted = update_ms;
    std::sort(sorted.begin(), sorted.end());
    summary.update_ms_median = sorted[sorted.size() / 2];
    summary.update_ms_max = sorted.back();
  }
  if (truth && !tracked_poses.empty()) {
    try {
      const AteResult ate = ComputeAte(*truth, tracked_poses, AteAlignment::kNone);
      summary.ate_rmse_m = ate.rmse_m;
      summary.ate_max_m = ate.max_m;
      summary.yaw_rmse_deg = ate.yaw_rmse_deg;
      // The same outside kidnaps (from the pick-up until recovered), so one
      // kidnap's few wrong scans do not hide the tracking accuracy.
      std::vector<TimedPose2> outside;
      for (const TimedPose2& p : tracked_poses) {
        bool inside = false;
        for (const KidnapOutcome& k : summary.kidnaps) {
          inside = inside || (p.t >= k.t_start && p.t <= (k.recovered_t ? *k.recovered_t : 1e300));
        }
        if (!inside) outside.push_back(p);
      }
      if (!outside.empty())
        summary.ate_rmse_outside_kidnaps_m = ComputeAte(*truth, outside, AteAlignment::kNone).rmse_m;
    } catch (const std::invalid_argument&) {
      summary.warnings.push_back("no pose inside the ground truth's time span");
    }
  }
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  WriteTum((staging / "poses.tum").string(), poses);
  diagnostics.Commit();
  fixes.Commit();
  nlohmann::json j;
  j["format"] = "twintag-run";
  j["version"] = 1;
  j["dataset"] = options.dataset_dir;
  j["map"] = options.map_yaml;
  j["tagdb"] = options.tagdb_path;
  j["init"] = options.init.kind == InitMode::Kind::kTags     ? "tags"
              : options.init.kind == InitMode::Kind::kGlobal ? "global"
                                                             : "pose";
  j["seed"] = options.seed;
  j["scans"] = summary.scans;
  j["updates"] = summary.updates;
  j["update_ms"] = {
      {"mean", summary.update_ms_mean}, {"median", summary.update_ms_median}, {"max", summary.update_ms_max}};
  j["images"] = summary.images;
  j["images_unreadable"] = summary.images_unreadable;
  j["detections"] = summary.detections;
  j["unknown_tag_sightings"] = summary.unknown_tag_sightings;
  j["tag_fixes"] = {{"ok", summary.fixes_ok},
                    {"not_ok", summary.fixes_not_ok},
                    {"gate_rejected", summary.gate_rejections},
                    {"conflict_rejected", summary.conflict_rejections},
                    {"confirmed", summary.confirmations}};
  j["initializations"] = summary.initializations;
  j["reinitializations"] = summary.relocalizations;
  j["lost_events"] = summary.lost_events;
  j["kidnaps_detected"] = 0;
  const auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  j["first_fix_t"] = opt(summary.first_fix_t);
  j["time_to_first_fix_s"] = opt(summary.time_to_first_fix_s);
  j["peak_particles"] = summary.peak_particles;
  j["wall_time_s"] = summary.wall_time_s;
  if (summary.has_truth) {
    nlohmann::json t;
    t["first_fix_error_m"] = opt(summary.first_fix_error_m);
    t["first_fix_error_deg"] = opt(summary.first_fix_error_deg);
    t["ate_rmse_m"] = opt(summary.ate_rmse_m);
    t["ate_max_m"] = opt(summary.ate_max_m);
    t["ate_rmse_outside_kidnaps_m"] = opt(summary.ate_rmse_outside_kidnaps_m);
    t["yaw_rmse_deg"] = opt(summary.yaw_rmse_deg);
    t["tracking_s"] = summary.tracking_s;
    t["confidently_wrong_s"] = summary.confidently_wrong_s;
    nlohmann::json ks = nlohmann::json::array();
    int detected = 0;
    for (const KidnapOutcome& k : summary.kidnaps) {
      if (k.detected_t) ++detected;
      ks.push_back({{"t_start", k.t_start},
                    {"t_end", k.t_end},
                    {"detected_t", opt(k.detected_t)},
                    {"next_fix_t", opt(k.next_fix_t)},
                    {"recovered_t", opt(k.recovered_t)}});
    }
    t["kidnaps"] = ks;
    j["kidnaps_detected"] = detected;
    j["truth"] = t;
  }
  if (summary.map_from_truth) {
    j["map_from_truth"] = {summary.map_from_truth->x, summary.map_from_truth->y, summary.map_from_truth->yaw};
  }
  j["scoring"] = {{"status", ScoringStatusName(summary.scoring)}, {"reason", summary.scoring_skipped_reason}};
  j["warnings"] = summary.warnings;
  WriteStringAtomically((staging / "summary.json").string(), j.dump(2) + "\n");
  out.Commit();
  return summary;
}

}  // namespace twintag::localization
