#pragma once
// Reading back what `twintag localize` wrote (docs/formats.md, "Run
// folder"): the report and the experiments both start from a run folder.

#include <optional>
#include <string>
#include <vector>

#include "twintag/common/trajectory.h"
#include "twintag/localization/particle.h"

namespace twintag::report {

struct DiagnosticsRow {
  double t = 0.0;
  int particles = 0;
  double var_x = 0.0;
  double var_y = 0.0;
  double var_yaw = 0.0;
  std::string state;        // uninitialized | tracking | lost
  std::string init_source;  // none | tags | global | pose
};

struct FixRow {
  double t = 0.0;
  std::string method;    // single | dual | multi
  std::string status;    // ok | ambiguous | too_few_tags | rejected
  std::string decision;  // initialized, relocalized, ..., baseline
  double x = 0.0, y = 0.0, yaw = 0.0;
  std::vector<int> tags;
};

// The figures of summary.json a report or an experiment shows.
struct RunFigures {
  std::string init;
  int scans = 0, updates = 0, images = 0, detections = 0;
  int fixes_ok = 0, initializations = 0, relocalizations = 0, lost_events = 0;
  double update_ms_median = 0.0, update_ms_max = 0.0, wall_time_s = 0.0, peak_particles = 0.0;
  std::optional<double> time_to_first_fix_s, first_fix_t;
  std::optional<double> first_fix_error_m, first_fix_error_deg, ate_rmse_m, ate_max_m, yaw_rmse_deg;
  double confidently_wrong_s = 0.0, tracking_s = 0.0;
  std::vector<std::string> warnings;
};

struct SnapshotFile {
  std::string path;
  int update = 0;  // Filter update (update_N.csv); -1 for a time snapshot (at_N.csv).
  double t = 0.0;
};

struct RunFolder {
  std::string dir;
  // Inputs as summary.json names them (paths as given to localize).
  std::string dataset_dir, map_yaml, tagdb_path;
  std::optional<Pose2> map_from_truth;
  RunFigures figures;
  std::vector<TimedPose2> poses;
  std::vector<DiagnosticsRow> diagnostics;
  std::vector<FixRow> fixes;
  std::vector<SnapshotFile> snapshots;  // Sorted by time; contents read on demand.
};

// Throws InputError naming the file and line of anything malformed.
RunFolder ReadRunFolder(const std::string& dir);
std::vector<localization::Particle> ReadSnapshot(const std::string& path);

// The diagnostics row in force at t (the last one at or before it); nullptr
// before the first.
const DiagnosticsRow* DiagnosticsAt(const std::vector<DiagnosticsRow>& rows, double t);

}  // namespace twintag::report
