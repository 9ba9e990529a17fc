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
#include "twintag/evaluation/ate.h"
#include "twintag/mapping/map_builder.h"
#include "twintag/mapping/map_export.h"
#include "twintag/replay/localize_job.h"
#include "twintag/sim/simulator.h"
#include "twintag/tagdb/survey.h"
#include "twintag/tagdb/tag_database.h"

#ifndef TWINTAG_DATA_DIR
#define TWINTAG_DATA_DIR "data"
#endif

namespace twintag::experiments {

namespace fs = std::filesystem;

std::string InputsLine(const ExperimentOptions& options) {
  if (options.inputs == "pipeline") {
    return "Inputs: end to end, the commissioning pipeline's own: each recording mapped by `twintag map` "
           "(`seed_K/commissioned/map/`) and its tags surveyed by `twintag survey` on that map's trajectory "
           "(`seed_K/commissioned/tags.yaml`); errors against the truth moved into the map's frame (SE(2) "
           "fit of the map's trajectory). The same tables on the true map and tags: `--inputs truth`.\n\n";
  }
  return "Inputs: the simulator's true map (`truth/map.yaml`) and true tag database (`truth/tags.yaml`), as "
         "in "
         "the paper; the same runs on the commissioning pipeline's own (the SLAM map and the surveyed tags): "
         "`--inputs pipeline`.\n\n";
}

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
  r.map_yaml = (dir / "truth" / "map.yaml").string();
  r.tagdb_yaml = (dir / "truth" / "tags.yaml").string();
  if (options.inputs == "pipeline") Commission(options, (dir.parent_path() / "commissioned").string(), &r);
  return r;
}

void Commission(const ExperimentOptions& options, const std::string& dir, Recording* rec) {
  const Dataset dataset = Dataset::Load(rec->dataset_dir);
  const mapping::MapBuildResult built = mapping::BuildMap(dataset, mapping::MapBuilderOptions());
  const fs::path map_dir = fs::path(dir) / "map";
  mapping::MapExportOptions export_options;
  export_options.overwrite = true;
  mapping::WriteMapFolder(map_dir.string(), dataset, built, export_options);
  tagdb::SurveyOptions survey;
  survey.threads = options.threads;
  survey.progress = false;
  const std::vector<TimedPose3> trajectory = ReadTum((map_dir / "trajectory.tum").string());
  const tagdb::SurveyResult surveyed = tagdb::RunSurvey(dataset, trajectory, survey);
  const fs::path tags = fs::path(dir) / "tags.yaml";
  tagdb::WriteTagDatabase(tags.string(), surveyed.database);
  // The map's frame is where the map builder started; the truth's, the
  // world's. Fit one to the other over the whole drive.
  std::vector<TimedPose2> map_trajectory;
  for (const TimedPose3& p : trajectory) map_trajectory.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  const evaluation::AteResult fit =
      evaluation::ComputeAte(rec->truth, map_trajectory, evaluation::AteAlignment::kSe2);
  const Pose2 map_from_truth = fit.truth_from_estimate.inverse();
  for (TimedPose2& p : rec->truth) p.pose = map_from_truth * p.pose;
  for (PathStop& s : rec->stops) s.map_from_base = map_from_truth * s.map_from_base;
  rec->map_from_truth = map_from_truth;
  rec->map_yaml = (map_dir / "map.yaml").string();
  rec->tagdb_yaml = tags.string();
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
  o.align_truth_to_map = request.align_truth_to_map;
  BaselineFixes baseline_fixes(o.fix);
  std::vector<replay::ReplayObserver*> observers;
  if (baselines) observers.push_back(&baseline_fixes);
  replay::RunLocalization(o, observers);
  if (baselines) *baselines = baseline_fixes.fixes();
  return replay::ReadRunFolder(request.out_dir);
}

LocalizeRequest InputsRequest(const Recording& rec, const std::string& init, const std::string& out_dir,
                              int seed, int threads) {
  LocalizeRequest request;
  request.dataset_dir = rec.dataset_dir;
  request.map_yaml = rec.map_yaml;
  request.tagdb_path = init == "tags" ? rec.tagdb_yaml : "";
  request.align_truth_to_map = rec.map_from_truth.has_value();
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
