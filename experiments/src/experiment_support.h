#pragma once
// What every experiment does: simulate a seed, localize it, read the run
// back, score against the truth, plot and tabulate.

#include <optional>
#include <string>
#include <vector>

#include "baseline_fixes.h"
#include "twintag/common/trajectory.h"
#include "twintag/experiments/experiment.h"
#include "twintag/localization/localizer.h"
#include "twintag/replay/run_folder.h"
#include "twintag/report/gnuplot.h"

namespace twintag::experiments {

// What every experiment's table was computed on, said in its results.md.
std::string InputsLine(const ExperimentOptions& options);

struct PathStop {
  int waypoint = 0;
  double t_arrive = 0.0;
  double t_leave = 0.0;
  Pose2 map_from_base;
};

struct Recording {
  std::string dataset_dir;
  std::vector<TimedPose2> truth;
  std::vector<PathStop> stops;
  std::vector<std::pair<double, double>> kidnaps;
  double t0 = 0.0;  // First ground-truth sample (the simulator starts truth and scans together).
  // What the localizer runs on: the truth's files, or the commissioned ones
  // (then truth and stops are in the map's frame).
  std::string map_yaml;
  std::string tagdb_yaml;
  std::optional<Pose2> map_from_truth;
};

// The world file of an experiment: the user's, or the bundled one.
std::string WorldFile(const ExperimentOptions& options, const std::string& bundled_name);

// Simulates one seed; with inputs "pipeline" also maps the recording and
// surveys its tags into `commissioned/` beside the dataset (Commission).
Recording Simulate(const ExperimentOptions& options, const std::string& world_file, int seed,
                   const std::string& dataset_dir);
// The commissioning pipeline on a recording: the map builder's map, the
// survey's tag database on its trajectory, and the truth moved into the
// map's frame (SE(2) fit of the map trajectory to the truth).
void Commission(const ExperimentOptions& options, const std::string& dir, Recording* rec);

struct LocalizeRequest {
  std::string dataset_dir;
  std::string map_yaml;
  std::string tagdb_path;  // Empty: LiDAR only.
  localization::InitMode init;
  std::vector<double> snapshot_times;
  int snapshot_every = 0;
  std::string out_dir;
  uint64_t seed = 1;
  int threads = 0;
  bool align_truth_to_map = false;  // The run's own scoring in the map's frame.
};
// With baselines, the experiments' baseline fixes are computed beside the
// replay (baseline_fixes.h).
replay::RunFolder Localize(const LocalizeRequest& request, std::vector<BaselineFix>* baselines = nullptr);
// Localize on the recording's map (and tags with init "tags"): the truth's,
// isolating the localizer from map and survey errors, or the commissioned ones.
LocalizeRequest InputsRequest(const Recording& rec, const std::string& init, const std::string& out_dir,
                              int seed, int threads);

// Error of the run's estimate at t (the last pose at or before t, within
// 0.5 s); nullopt when the run had no estimate then.
std::optional<double> PositionErrorAt(const replay::RunFolder& run, const std::vector<TimedPose2>& truth,
                                      double t);

// PNG + SVG named `name` in dir; both file names appended to files.
void PlotInto(const report::PlotSpec& spec, const std::string& dir, const std::string& name,
              std::vector<std::string>* files);

std::string Fixed(double v, int digits);
double Rms(const std::vector<double>& v);
double Mean(const std::vector<double>& v);
double Median(std::vector<double> v);

}  // namespace twintag::experiments
