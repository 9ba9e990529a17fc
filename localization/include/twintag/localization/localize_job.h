#pragma once
// `twintag localize`: a dataset, a map and a tag database in, a run folder
// out (poses.tum, diagnostics.csv, tag_fixes.csv, summary.json, optional
// particle snapshots). With ground truth in the dataset the summary also
// scores the run (first-fix error, ATE, confidently-wrong time, kidnaps).

#include <optional>
#include <string>
#include <vector>

#include "twintag/localization/amcl_params.h"
#include "twintag/localization/localizer.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/tagdb/detector.h"

namespace twintag::localization {

struct LocalizeOptions {
  std::string dataset_dir;
  std::string map_yaml;
  std::string tagdb_path;   // Empty: LiDAR only.
  std::string params_path;  // Empty: defaults.
  std::string out_dir;
  InitMode init;
  uint64_t seed = 1;
  int snapshot_every = 0;  // Particle snapshot every N filter updates; 0 = none.
  // Also a snapshot after the first scan at or after each of these times
  // (the experiments' path points), updated or not; sorted on use.
  std::vector<double> snapshot_times;
  bool overwrite = false;
  bool progress = true;
  int threads = 0;  // Tag detection threads; 0 = all cores.
  // Score against ground truth in the map's own frame: a map built by SLAM
  // starts wherever the robot did, so the truth is moved into it by the best
  // rigid 2D fit of the map folder's trajectory.tum to the ground truth.
  bool align_truth_to_map = false;
  tagdb::DetectorOptions detector;  // Full resolution; see bench/localization.
  TagMeasurementModel measurement;
  TagFixOptions fix;

  std::string Check() const;
};

struct KidnapOutcome {
  double t_start = 0.0;
  double t_end = 0.0;
  std::optional<double> detected_t;   // First lost / relocalized after t_start.
  std::optional<double> next_fix_t;   // First ok dual/multi-tag fix after t_end.
  std::optional<double> recovered_t;  // First tracking with error < 0.2 m after t_end.
};

enum class ScoringStatus {
  kScored,   // Against the dataset's ground truth.
  kNoTruth,  // The dataset has none.
  kSkipped,  // It has some that cannot be read (see scoring_skipped_reason).
};

struct LocalizeSummary {
  int scans = 0;
  int updates = 0;
  double update_ms_mean = 0.0;
  double update_ms_median = 0.0;
  double update_ms_max = 0.0;
  int images = 0;
  int images_unreadable = 0;
  int detections = 0;
  int unknown_tag_sightings = 0;
  int fixes_ok = 0;
  int fixes_not_ok = 0;
  int gate_rejections = 0;
  int conflict_rejections = 0;
  int confirmations = 0;
  int initializations = 0;
  int relocalizations = 0;
  int lost_events = 0;
  std::optional<double> first_fix_t;          // When tracking first started.
  std::optional<double> time_to_first_fix_s;  // From the first scan.
  double peak_particles = 0;
  double wall_time_s = 0.0;
  // With ground truth. Unreadable truth (groundtruth.tum, truth/kidnaps.csv
  // written by another tool) skips the scoring, never the run.
  ScoringStatus scoring = ScoringStatus::kNoTruth;
  std::string scoring_skipped_reason;
  bool has_truth = false;
  std::optional<Pose2> map_from_truth;  // With align_truth_to_map.
  std::optional<double> first_fix_error_m;
  std::optional<double> first_fix_error_deg;
  std::optional<double> ate_rmse_m;  // Over the poses with state tracking.
  std::optional<double> ate_max_m;
  std::optional<double> ate_rmse_outside_kidnaps_m;
  std::optional<double> yaw_rmse_deg;
  double confidently_wrong_s = 0.0;  // State tracking, error > 0.5 m.
  double tracking_s = 0.0;
  std::vector<KidnapOutcome> kidnaps;
  std::vector<std::string> warnings;
};

const char* ScoringStatusName(ScoringStatus status);

// Throws InputError for bad inputs, JobError when the job cannot finish.
LocalizeSummary RunLocalization(const LocalizeOptions& options);

}  // namespace twintag::localization
