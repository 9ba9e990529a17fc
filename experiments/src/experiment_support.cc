#include "experiment_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "twintag/common/csv.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/truth_kidnaps.h"
#include "twintag/replay/localize_job.h"
#include "twintag/sim/simulator.h"

#ifndef TWINTAG_DATA_DIR
#define TWINTAG_DATA_DIR "data"
#endif

namespace twintag::experiments {

namespace fs = std::filesystem;

std::string WorldFile(const ExperimentOptions& options, const std::string& bundled_name) {
  if (!options.world_file.empty()) return options.world_file;
  const fs::path bundled = fs::path(TWINTAG_DATA_DIR) / "worlds" / (bundled_name + ".yaml");
  if (!fs::exists(bundled)) {
    throw InputError({bundled.string(), 0, ""}, "the bundled world is missing; pass --world FILE");
  }
  return bundled.string();
}

Recording Simulate(const ExperimentOptions& options, const std::string& world_file, int seed,
                   const std::string& dataset_dir) {
  sim::SimulateOptions sim;
  sim.world_file = world_file;
  sim.variant = options.fast ? "fast" : "";
  sim.out_dir = dataset_dir;
  sim.seed = seed;
  sim.progress = false;
  sim.threads = options.threads;
  sim::RunSimulation(sim);

  Recording r;
  r.dataset_dir = dataset_dir;
  const fs::path dir(dataset_dir);
  for (const TimedPose3& p : ReadTum((dir / "groundtruth.tum").string()))
    r.truth.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  CsvReader stops((dir / "truth" / "stops.csv").string(),
                  {"waypoint", "t_arrive", "t_leave", "x", "y", "yaw"});
  while (stops.Next()) {
    r.stops.push_back({static_cast<int>(stops.Double(0)), stops.Double(1), stops.Double(2),
                       Pose2(stops.Double(3), stops.Double(4), stops.Double(5))});
  }
  for (const KidnapInterval& k : ReadKidnaps((dir / "truth" / "kidnaps.csv").string()))
    r.kidnaps.emplace_back(k.t_start, k.t_end);
  r.t0 = r.truth.empty() ? 0.0 : r.truth.front().t;
  return r;
}

replay::RunFolder Localize(const LocalizeRequest& request, std::vector<BaselineFix>* baselines) {
  replay::LocalizeOptions o;
  o.dataset_dir = request.dataset_dir;
  o.map_yaml = request.map_yaml;
  o.tagdb_path = request.tagdb_path;
  o.out_dir = request.out_dir;
  o.init = request.init;
  o.seed = request.seed;
  o.snapshot_times = request.snapshot_times;
  o.snapshot_every = request.snapshot_every;
  o.progress = false;
  o.threads = request.threads;
  BaselineFixes baseline_fixes(o.fix);
  std::vector<replay::ReplayObserver*> observers;
  if (baselines) observers.push_back(&baseline_fixes);
  replay::RunLocalization(o, observers);
  if (baselines) *baselines = baseline_fixes.fixes();
  return replay::ReadRunFolder(request.out_dir);
}

LocalizeRequest TruthRequest(const Recording& rec, const std::string& init, const std::string& out_dir,
                             int seed, int threads) {
  LocalizeRequest request;
  request.dataset_dir = rec.dataset_dir;
  request.map_yaml = (fs::path(rec.dataset_dir) / "truth" / "map.yaml").string();
  request.tagdb_path = init == "tags" ? (fs::path(rec.dataset_dir) / "truth" / "tags.yaml").string() : "";
  request.init = *localization::ParseInitMode(init);
  request.out_dir = out_dir;
  request.seed = static_cast<uint64_t>(seed);
  request.threads = threads;
  return request;
}

std::optional<double> PositionErrorAt(const replay::RunFolder& run, const std::vector<TimedPose2>& truth,
                                      double t) {
  const auto it = std::upper_bound(run.poses.begin(), run.poses.end(), t,
                                   [](double value, const TimedPose2& p) { return value < p.t; });
  if (it == run.poses.begin()) return std::nullopt;
  const TimedPose2& p = *std::prev(it);
  if (t - p.t > 0.5) return std::nullopt;
  const std::optional<Pose2> gt = InterpolatePose(truth, p.t);
  if (!gt) return std::nullopt;
  return std::hypot(p.pose.x - gt->x, p.pose.y - gt->y);
}

void PlotInto(const report::PlotSpec& spec, const std::string& dir, const std::string& name,
              std::vector<std::string>* files) {
  report::RenderPlot(spec, (fs::path(dir) / (name + ".png")).string(),
                     (fs::path(dir) / (name + ".svg")).string());
  files->push_back(name + ".png");
  files->push_back(name + ".svg");
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

double Rms(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace twintag::experiments
