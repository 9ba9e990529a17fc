#pragma once
// The run folder `twintag localize` writes and the report and the
// experiments read (docs/formats.md, "Run folder"): poses.tum,
// diagnostics.csv, tag_fixes.csv, summary.json and particle snapshots. This
// file is its only owner: every column, key and state name is written and
// read here, from the enums' own name tables.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/trajectory.h"
#include "twintag/evaluation/run_scoring.h"
#include "twintag/localization/localizer.h"
#include "twintag/localization/particle.h"
#include "twintag/localization/tag_fix.h"

namespace twintag::replay {

inline constexpr char kPosesFile[] = "poses.tum";
inline constexpr char kDiagnosticsFile[] = "diagnostics.csv";
inline constexpr char kFixesFile[] = "tag_fixes.csv";
inline constexpr char kSummaryFile[] = "summary.json";
inline constexpr char kSnapshotDir[] = "snapshots";

// One per scan.
struct DiagnosticsRow {
  double t = 0.0;
  int particles = 0;  // 0 without an estimate; so are the variances.
  double var_x = 0.0;
  double var_y = 0.0;
  double var_yaw = 0.0;
  localization::LocalizerState state = localization::LocalizerState::kUninitialized;
  localization::InitSource init_source = localization::InitSource::kNone;
  // The estimate's position standard deviations along its covariance's
  // axes (0 without a pose), and whether the localizer said degraded.
  double sigma_major = 0.0;
  double sigma_minor = 0.0;
  bool degraded = false;
};

// One per tag fix the localizer took (dual or multi-tag; a single tag never
// starts it).
struct FixRow {
  double t = 0.0;
  localization::TagFixMethod method = localization::TagFixMethod::kNone;
  localization::TagFixStatus status = localization::TagFixStatus::kOk;
  localization::TagDecision decision = localization::TagDecision::kNoFix;
  Pose2 map_from_base;
  std::vector<int> tags;
  double fit = 0.0;    // Scan fit at the fix.
  std::string reason;  // Why not ok ("" when ok).
};

// The counters of summary.json.
struct RunCounts {
  int scans = 0;
  int updates = 0;
  double update_ms_mean = 0.0;
  double update_ms_median = 0.0;
  double update_ms_max = 0.0;
  // CPU per scan (this thread; filter, refinement and checks, no loading).
  double scan_cpu_ms_mean = 0.0;
  double scan_cpu_ms_median = 0.0;
  double scan_cpu_ms_max = 0.0;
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
  int doubtful_events = 0;  // Tracking -> doubtful.
  // The filter's best cluster jumped to a look-alike place and was re-seeded
  // at the estimate (Localizer::filter_reseeds).
  int filter_reseeds = 0;
  // The odometry's distance scale at the end (Localizer::odometry_scale) and
  // the travel the scans taught it over.
  double odometry_scale = 1.0;
  double odometry_scale_travel_m = 0.0;
  // The odometry's noise along the travel the carried covariance grew by at
  // the end (given or learnt; 0: nav2's alphas).
  double odometry_along_sigma = 0.0;
  std::optional<double> first_fix_t;          // When tracking first started.
  std::optional<double> time_to_first_fix_s;  // From the first scan.
  double peak_particles = 0.0;
};

// summary.json.
struct RunSummary {
  // The inputs as given to localize.
  std::string dataset_dir, map_yaml, tagdb_path;
  localization::InitMode::Kind init = localization::InitMode::Kind::kTags;
  uint64_t seed = 1;
  RunCounts counts;
  double wall_time_s = 0.0;
  // Unreadable truth (another tool's truth folder) skips the scoring, never
  // the run.
  evaluation::ScoringStatus scoring = evaluation::ScoringStatus::kNoTruth;
  std::string scoring_skipped_reason;
  std::optional<evaluation::RunScore> score;  // With readable ground truth.
  std::optional<Pose2> map_from_truth;        // Truth aligned to a SLAM map (--align-truth).
  std::vector<std::string> warnings;
  std::string odometry_scale_from;  // Where the starting odometry scale came from.
  std::string covariance_growth;    // What the carried estimate's covariance grew by.
};

struct SnapshotFile {
  std::string path;
  int update = 0;  // Filter update (update_N.csv); -1 for a time snapshot (at_N.csv).
  double t = 0.0;
};

struct RunFolder {
  std::string dir;
  RunSummary summary;
  std::vector<TimedPose2> poses;
  std::vector<DiagnosticsRow> diagnostics;
  std::vector<FixRow> fixes;
  std::vector<SnapshotFile> snapshots;  // Sorted by time; contents read on demand.
};

// Writing: into a folder being staged (the caller commits it).
void WriteDiagnostics(const std::string& path, const std::vector<DiagnosticsRow>& rows);
void WriteFixes(const std::string& path, const std::vector<FixRow>& rows);
void WriteRunSummary(const std::string& path, const RunSummary& summary);
// snapshots/update_N.csv (update >= 0) or snapshots/at_N.csv (index of the
// scan, update < 0) under dir.
std::string SnapshotName(int update, size_t scan_index);
void WriteSnapshot(const std::string& path, double t, const std::vector<localization::Particle>& particles);

// Reading: throws InputError naming the file and line (or key) of anything
// malformed.
RunFolder ReadRunFolder(const std::string& dir);
RunSummary ReadRunSummary(const std::string& path);
std::vector<localization::Particle> ReadSnapshot(const std::string& path);

// The diagnostics row in force at t (the last one at or before it); nullptr
// before the first.
const DiagnosticsRow* DiagnosticsAt(const std::vector<DiagnosticsRow>& rows, double t);

}  // namespace twintag::replay
