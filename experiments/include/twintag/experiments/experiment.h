#pragma once
// `twintag experiment NAME`: the paper's experiments regenerated from our own
// runs. Each simulates a bundled world over K seeds, localizes the
// recordings, and writes plots (PNG + SVG, gnuplot), `results.md` and the
// runs themselves into one folder.
//  - factory, trap (Section 4.3): classic global AMCL (LiDAR only) against
//    the dual-tag start-up on the same recording; particle snapshots, x / y
//    variance and particle count at the path points (Figs. 13-17), success
//    rate and time to convergence.
//  - distance (Section 4.4, Fig. 19): single- vs dual-tag fix error in x, y
//    and rotation at 1-5 m, and the tag's own rotation error.
//  - multitag (Fig. 10): three or more tags in view, the least-squares fit
//    against each pair alone.

#include <optional>
#include <string>
#include <vector>

namespace twintag::experiments {

struct ExperimentOptions {
  std::string name;  // factory | trap | distance | multitag
  std::string out_dir;
  int seeds = 3;
  bool fast = false;       // The worlds' `fast` variants (the test suite's runs).
  std::string world_file;  // Empty: the bundled world of that name.
  bool overwrite = false;
  bool progress = true;
  int threads = 0;  // Rendering and detection threads; 0 = all cores.
  // What the localizer runs on: "truth" (the simulator's map and tags, as
  // the paper) or "pipeline" (end to end: each recording mapped by the map
  // builder and its tags surveyed first; scored in the map's frame).
  std::string inputs = "truth";

  std::string Check() const;  // Empty if valid.
};

const std::vector<std::string>& ExperimentNames();

// One path point (a waypoint where the robot stops), one method, averaged
// over the seeds.
struct PathPointResult {
  int waypoint = 0;
  double t_mean = 0.0;  // Time since the first scan.
  double var_x = 0.0;   // Mean over seeds of the particle variance (m^2).
  double var_y = 0.0;
  double particles = 0.0;      // Mean particle count.
  double error_m = 0.0;        // Mean position error of the estimate (NaN: no estimate in any seed).
  double correct_share = 0.0;  // Seeds tracking with error < 0.2 m there.
};

struct StartupMethodResult {
  std::string method;  // classic | proposed
  int runs = 0;
  int converged = 0;  // Right (tracking, < 0.2 m) for 5 s without a break, before the first kidnap.
  std::vector<double> convergence_s;      // Per converged run, since the first scan.
  std::vector<double> max_error_after_m;  // Per converged run: worst error after converging.
  std::vector<double> first_sighting_s;   // First dual/multi-tag fix, per run that had one.
  std::vector<PathPointResult> path_points;
  double peak_particles_mean = 0.0;
  int kidnaps = 0, kidnaps_recovered = 0;
};

struct DistanceRow {
  std::string method;  // single | dual
  int distance_m = 0;
  int fixes = 0;
  double rms_x_m = 0.0, rms_y_m = 0.0, rms_yaw_deg = 0.0;
  double rms_tag_rotation_deg = 0.0;  // The tag's measured rotation (single only).
};

struct MultitagRow {
  std::string method;  // "least squares (N tags)" or "pair A-B"
  int fixes = 0;
  double rms_position_m = 0.0;
  double rms_yaw_deg = 0.0;
};

enum class ExperimentStatus {
  kReproduced,     // The paper's qualitative result holds in these runs.
  kNotReproduced,  // It does not: results.md says which part.
};

struct ExperimentSummary {
  ExperimentStatus status = ExperimentStatus::kReproduced;
  std::vector<std::string> findings;  // One line per qualitative check, with its numbers.
  std::vector<StartupMethodResult> startup;
  std::vector<DistanceRow> distance;
  std::vector<MultitagRow> multitag;
  std::vector<std::string> files;  // Relative to out_dir.
  double wall_time_s = 0.0;
};

// Throws InputError on bad options or worlds, JobError when a stage fails.
// The output folder appears only when the experiment finished.
ExperimentSummary RunExperiment(const ExperimentOptions& options);

}  // namespace twintag::experiments
