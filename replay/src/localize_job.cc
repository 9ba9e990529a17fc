#include "twintag/replay/localize_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "twintag/common/atomic_output.h"
#include "twintag/common/files.h"
#include "twintag/evaluation/ate.h"
#include "twintag/live/param_readers.h"
#include "twintag/mapping/map_io.h"
#include "twintag/replay/run_recorder.h"
#include "twintag/tagdb/image_detection.h"

namespace twintag::replay {
namespace fs = std::filesystem;
using localization::InitMode;

std::string LocalizeOptions::Check() const {
  if (dataset_dir.empty()) return "a dataset folder is required";
  if (map_yaml.empty()) return "--map is required";
  if (out_dir.empty()) return "--out is required";
  if (snapshot_every < 0) return "--snapshots every:N needs N >= 1";
  if (threads < 0) return "--threads must be >= 0";
  if (const std::string why = detector.Check(); !why.empty()) return "detector: " + why;
  if (const std::string why = fix.Check(); !why.empty()) return "tag fix: " + why;
  if (const std::string why = measurement.Check(); !why.empty()) return "tag measurement: " + why;
  return "";
}

namespace {

std::vector<ImageTags> MeasureAllImages(const Dataset& dataset, const tagdb::TagDatabase& database,
                                        const LocalizeOptions& options) {
  tagdb::DetectorOptions detector = options.detector;
  if (dataset.info.tags) detector.family = dataset.info.tags->family;
  const std::vector<tagdb::ImageDetections> found =
      tagdb::DetectInImages(dataset, detector, options.threads, options.progress);
  const double default_size = dataset.info.tags ? dataset.info.tags->size_m : 0.16;
  std::vector<ImageTags> out(found.size());
  for (size_t i = 0; i < found.size(); ++i) {
    out[i].readable = found[i].readable;
    out[i].detections = static_cast<int>(found[i].detections.size());
    out[i].observations = MeasureTags(
        found[i].detections, *dataset.camera, dataset.info.camera->base_from_camera, database, default_size,
        options.measurement, localization::YawRateAt(dataset.odometry, dataset.images[i].t));
  }
  return out;
}

// The scorer as an observer of the replay.
class ScoringObserver : public ReplayObserver {
 public:
  explicit ScoringObserver(evaluation::RunScorer* scorer) : scorer_(scorer) {}

  void OnScan(const ScanStep& step, const localization::Localizer& /*localizer*/) override {
    const localization::ScanOutput& out = *step.output;
    if (step.StartedWithoutTags()) scorer_->OnInitialized(step.t, out.map_from_base);
    std::optional<Pose2> pose;
    if (out.has_pose) pose = out.map_from_base;
    std::optional<Eigen::Matrix3d> covariance;
    if (out.has_pose) covariance = out.covariance;
    const bool doubtful = out.state == localization::LocalizerState::kDoubtful;
    scorer_->OnScan(step.t, step.dt, out.state == localization::LocalizerState::kTracking || doubtful, pose,
                    out.scan.became_lost, out.degraded, covariance, doubtful);
  }

  void OnImage(const ImageStep& step, const localization::Localizer& /*localizer*/) override {
    if (!step.output) return;
    const localization::TagSightingResult& r = step.output->sighting;
    if (r.fix.method == localization::TagFixMethod::kNone) return;
    if (r.decision == localization::TagDecision::kInitialized)
      scorer_->OnInitialized(step.last_scan_t, step.output->map_from_base);
    scorer_->OnTagFix(step.image->t, r.fix.ok(), r.decision == localization::TagDecision::kRelocalized);
  }

 private:
  evaluation::RunScorer* scorer_;
};

// The odometry's four noise figures as summary.json's covariance_growth words them.
std::string NoiseText(const localization::OdometryErrorParams& n) {
  char text[160];
  std::snprintf(text, sizeof(text),
                "%.4f m along, %.4f m sideways per sqrt m; %.4f rad per sqrt m, %.4f per sqrt rad",
                n.along_per_sqrt_m, n.lateral_per_sqrt_m, n.yaw_per_sqrt_m, n.yaw_per_sqrt_rad);
  return text;
}

}  // namespace

ReplayInputs LoadReplayInputs(const LocalizeOptions& options) {
  ReplayInputs in;
  if (!options.params_path.empty()) {
    live::ParamsReport report;
    in.params = live::ReadAmclParamsFile(options.params_path, &report);
    if (!report.node_keys.empty()) {
      std::string keys;
      for (const std::string& key : report.node_keys) keys += (keys.empty() ? "" : ", ") + key;
      in.warnings.push_back(options.params_path + ": the node's keys have no meaning to a replay: " + keys);
    }
  }
  in.dataset = Dataset::Load(options.dataset_dir);
  const Dataset& dataset = in.dataset;
  if (dataset.scans.empty())
    throw InputError({dataset.PathOf("scans.csv"), 0, ""}, "the dataset has no scan");
  if (dataset.odometry.empty())
    throw InputError({dataset.PathOf("odom.csv"), 0, ""}, "the dataset has no odometry");
  if (!in.params.motion.robot_model_type_given) {
    in.params.motion.robot_model_type = dataset.info.drive == DriveType::kOmni
                                            ? localization::RobotModelType::kOmni
                                            : localization::RobotModelType::kDifferential;
  }
  in.grid = mapping::ReadMap(options.map_yaml);
  in.odometry_scale_from = in.params.motion.odometry_scale_given ? "the parameters" : "the default (1)";
  if (const std::string used = localization::ApplyMapOdometryCalibration(options.map_yaml, &in.params);
      !used.empty()) {
    if (used.rfind("ignored", 0) == 0) {
      in.warnings.push_back("the map folder's odometry.yaml " + used);
    } else {
      in.odometry_scale_from = used;
    }
  }
  const localization::MotionModelParams& motion = in.params.motion;
  if (motion.odometry_noise_known()) {
    char scale_sigma[32];
    std::snprintf(scale_sigma, sizeof(scale_sigma), "%.4f", motion.odometry_scale_sigma);
    in.covariance_growth = "the odometry's noise (" +
                           NoiseText({motion.odometry_along_sigma, motion.odometry_lateral_sigma,
                                      motion.odometry_yaw_sigma_per_m, motion.odometry_yaw_sigma_per_rad}) +
                           ") and its scale's error (" + scale_sigma + ")";
  } else {
    in.covariance_growth =
        motion.learn_odometry_noise
            ? "the motion model's alphas (the odometry's noise unknown, and the scans fixed "
              "too little travel to learn it)"
            : "the motion model's alphas (the odometry's noise unknown)";
  }
  in.field = localization::DistanceField::Build(in.grid, in.params.sensor.laser_likelihood_max_dist);
  if (!options.tagdb_path.empty()) {
    in.database = tagdb::ReadTagDatabase(options.tagdb_path);
    if (dataset.info.tags && dataset.info.tags->family != in.database->family) {
      throw InputError({options.tagdb_path, 0, "family"}, "the tag database is for " + in.database->family +
                                                              " but the dataset's tags are " +
                                                              dataset.info.tags->family);
    }
    if (!dataset.camera) in.warnings.push_back("the dataset has no camera: the tag database is not used");
  }
  in.tags_available = in.database.has_value() && dataset.camera.has_value();
  if (options.init.kind == InitMode::Kind::kTags && !in.tags_available) {
    throw InputError(
        {}, "--init tags needs --tagdb and a dataset with a camera (use --init global or pose:X,Y,YAW)");
  }
  if (in.tags_available) in.image_tags = MeasureAllImages(dataset, *in.database, options);
  return in;
}

ScoringTruth LoadScoringTruth(const Dataset& dataset, const LocalizeOptions& options) {
  ScoringTruth truth;
  std::string unreadable = dataset.groundtruth_error;
  const std::string kidnaps_path = dataset.PathOf("truth/kidnaps.csv");
  try {
    if (IsRegularFile(kidnaps_path)) truth.kidnaps = ReadKidnaps(kidnaps_path);
  } catch (const InputError& e) {
    unreadable = e.what();
  }
  if (!unreadable.empty()) {
    truth.status = evaluation::ScoringStatus::kSkipped;
    truth.skipped_reason = unreadable;
    truth.kidnaps.clear();
    return truth;
  }
  if (!dataset.groundtruth) return truth;
  truth.status = evaluation::ScoringStatus::kScored;
  truth.map_from_base = evaluation::ToPose2(*dataset.groundtruth);
  if (options.align_truth_to_map) {
    const std::string trajectory_path =
        (fs::path(options.map_yaml).parent_path() / "trajectory.tum").string();
    if (!IsRegularFile(trajectory_path))
      throw InputError({trajectory_path, 0, ""}, "--align-truth needs the map folder's trajectory.tum");
    const evaluation::AteResult fit = evaluation::ComputeAte(
        truth.map_from_base, evaluation::ToPose2(ReadTum(trajectory_path)), evaluation::AteAlignment::kSe2);
    const Pose2 map_from_truth = fit.truth_from_estimate.inverse();
    for (TimedPose2& p : truth.map_from_base) p.pose = map_from_truth * p.pose;
    truth.map_from_truth = map_from_truth;
  }
  return truth;
}

LocalizeSummary RunLocalization(const LocalizeOptions& options,
                                const std::vector<ReplayObserver*>& extra_observers) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  const auto wall_start = std::chrono::steady_clock::now();
  const ReplayInputs inputs = LoadReplayInputs(options);
  const ScoringTruth truth = LoadScoringTruth(inputs.dataset, options);

  LocalizeSummary summary;
  summary.dataset_dir = options.dataset_dir;
  summary.map_yaml = options.map_yaml;
  summary.tagdb_path = options.tagdb_path;
  summary.init = options.init.kind;
  summary.seed = options.seed;
  summary.scoring = truth.status;
  summary.scoring_skipped_reason = truth.skipped_reason;
  summary.map_from_truth = truth.map_from_truth;
  summary.warnings = inputs.warnings;
  summary.odometry_scale_from = inputs.odometry_scale_from;
  summary.covariance_growth = inputs.covariance_growth;
  if (truth.status == evaluation::ScoringStatus::kSkipped)
    summary.warnings.push_back("scoring skipped, unreadable truth: " + truth.skipped_reason);

  localization::LocalizerSetup setup;
  setup.grid = &inputs.grid;
  setup.field = &inputs.field;
  setup.database = inputs.tags_available ? &*inputs.database : nullptr;
  setup.laser = inputs.dataset.info.laser;
  setup.params = inputs.params;
  setup.fix = options.fix;
  setup.init = options.init;
  setup.seed = options.seed;
  localization::StreamingLocalizer stream(setup);
  AtomicDirectory out(options.out_dir, options.overwrite);
  const fs::path staging = out.staging_path();
  RunRecorder recorder(inputs,
                       {options.snapshot_every, options.snapshot_times, (staging / kSnapshotDir).string()});
  std::vector<ReplayObserver*> observers = {&recorder};
  std::optional<evaluation::RunScorer> scorer;
  std::optional<ScoringObserver> scoring;
  if (truth.status == evaluation::ScoringStatus::kScored) {
    scorer.emplace(truth.map_from_base, truth.kidnaps);
    scoring.emplace(&*scorer);
    observers.push_back(&*scoring);
  }
  observers.insert(observers.end(), extra_observers.begin(), extra_observers.end());
  Replay(inputs, &stream, observers, options.progress);

  summary.counts = recorder.Counts();
  const localization::Localizer& localizer = stream.localizer();
  if (localizer.odometry_noise_source() == localization::Localizer::NoiseSource::kLearnt) {
    summary.covariance_growth =
        "the motion model's alphas for the first " +
        std::to_string(static_cast<int>(std::lround(localizer.odometry_noise_learnt_at_m()))) +
        " m the scans fixed, then the odometry's noise learnt from them (at the end: " +
        NoiseText(localizer.odometry_noise()) + ") and its scale's error";
  }
  summary.warnings.insert(summary.warnings.end(), recorder.warnings().begin(), recorder.warnings().end());
  if (scorer) summary.score = scorer->Finish(&summary.warnings);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  WriteTum((staging / kPosesFile).string(), recorder.poses());
  WriteDiagnostics((staging / kDiagnosticsFile).string(), recorder.diagnostics());
  WriteFixes((staging / kFixesFile).string(), recorder.fixes());
  WriteRunSummary((staging / kSummaryFile).string(), summary);
  out.Commit();
  return summary;
}

}  // namespace twintag::replay
