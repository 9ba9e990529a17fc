#pragma once
// `twintag localize`: a dataset, a map and a tag database in, a run folder
// out (run_folder.h). Stages: load -> replay (the localizer with observers)
// -> score -> write. With readable ground truth in the dataset the summary
// also scores the run; unreadable truth skips the scoring, never the run.

#include <optional>
#include <string>
#include <vector>

#include "twintag/localization/amcl_params.h"
#include "twintag/localization/localizer.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/replay/replay.h"
#include "twintag/replay/run_folder.h"
#include "twintag/tagdb/detector.h"

namespace twintag::replay {

struct LocalizeOptions {
  std::string dataset_dir;
  std::string map_yaml;
  std::string tagdb_path;   // Empty: LiDAR only.
  std::string params_path;  // Empty: defaults.
  std::string out_dir;
  localization::InitMode init;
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
  localization::TagMeasurementModel measurement;
  localization::TagFixOptions fix;

  std::string Check() const;
};

using LocalizeSummary = RunSummary;

// Load stage: parameters, dataset, map, distance field, tag database and
// every image's tags. Throws InputError for bad inputs.
ReplayInputs LoadReplayInputs(const LocalizeOptions& options);

// The truth a run is scored against; unreadable truth is reported, not
// thrown (a foreign truth folder must not stop the run).
struct ScoringTruth {
  evaluation::ScoringStatus status = evaluation::ScoringStatus::kNoTruth;
  std::string skipped_reason;
  std::vector<TimedPose2> map_from_base;  // In the map's frame.
  std::vector<KidnapInterval> kidnaps;
  std::optional<Pose2> map_from_truth;  // With align_truth_to_map.
};
ScoringTruth LoadScoringTruth(const Dataset& dataset, const LocalizeOptions& options);

// The whole job. Extra observers (the experiments' baselines) see every
// step after the job's own. Throws InputError for bad inputs, JobError when
// the job cannot finish.
LocalizeSummary RunLocalization(const LocalizeOptions& options,
                                const std::vector<ReplayObserver*>& extra_observers = {});

}  // namespace twintag::replay
