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
inline constexpr const char* kInputsLine =
    "Inputs: the simulator's true map (`truth/map.yaml`) and true tag database (`truth/tags.yaml`), as in "
    "the paper; the commissioning pipeline's own (the SLAM map and the surveyed tags) are measured in "
    "docs/measurements.md (the README demo).\n\n";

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
};

// The world file of an experiment: the user's, or the bundled one.
std::string WorldFile(const ExperimentOptions& options, const std::string& bundled_name);

Recording Simulate(const ExperimentOptions& options, const std::string& world_file, int seed,
                   const std::string& dataset_dir);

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
};
// With baselines, the experiments' baseline fixes are computed beside the
// replay (baseline_fixes.h).
replay::RunFolder Localize(const LocalizeRequest& request, std::vector<BaselineFix>* baselines = nullptr);
// Localize on the recording's own truth map (and truth tags with init
// "tags"); the experiments isolate the localizer from map and survey errors.
LocalizeRequest TruthRequest(const Recording& rec, const std::string& init, const std::string& out_dir,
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
