// The paper's Section 4.4 (Fig. 19): how the single-tag fix (the tag's full
// measured pose) and the dual-tag fix (two tag positions only) degrade with
// the distance to the tags, from the fixes taken while the robot stands.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "experiment_support.h"
#include "experiments_impl.h"
#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/dataset.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::experiments {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = kDegPerRad;

struct Errors {
  std::vector<double> x, y, yaw_deg;
};

const PathStop* StopAt(const Recording& rec, double t) {
  for (const PathStop& s : rec.stops)
    if (t >= s.t_arrive && t <= s.t_leave) return &s;
  return nullptr;
}

report::PlotSpec DistancePlot(const std::map<std::pair<std::string, int>, Errors>& cells,
                              const std::string& title, const std::string& y_label,
                              std::vector<double> Errors::*field, double scale,
                              const std::vector<std::string>& methods) {
  report::PlotSpec spec;
  spec.title = title;
  spec.x_label = "camera distance to the tags (m)";
  spec.y_label = y_label;
  const std::map<std::string, std::string> colors = {{"single", "#c03030"}, {"dual", "#2060c0"}};
  for (const std::string& method : methods) {
    report::PlotSeries s;
    s.title = method + "-tag";
    s.style = report::PlotStyle::kLinesPoints;
    s.color = colors.at(method);
    for (const auto& [key, e] : cells) {
      if (key.first != method) continue;
      s.x.push_back(key.second);
      s.y.push_back(Rms(e.*field) * scale);
    }
    if (!s.x.empty()) spec.series.push_back(s);
  }
  return spec;
}

using Cells = std::map<std::pair<std::string, int>, Errors>;  // (method, distance) -> errors.

// Per seed: simulate, localize on the truth, and bin every fix taken at a
// stop by method and distance.
Cells CollectErrors(const ExperimentOptions& options, const std::string& world, const fs::path& out) {
  Cells cells;
  for (int seed = 1; seed <= options.seeds; ++seed) {
    const fs::path seed_dir = out / ("seed_" + std::to_string(seed));
    fs::create_directories(seed_dir);
    if (options.progress) std::fprintf(stderr, "experiment distance: seed %d of %d\n", seed, options.seeds);
    const Recording rec = Simulate(options, world, seed, (seed_dir / "dataset").string());
    const DatasetInfo info = ReadDatasetInfo((fs::path(rec.dataset_dir) / "dataset.yaml").string());
    const Eigen::Vector3d camera_in_base = info.camera->base_from_camera.translation();
    // The localizer's tags (the truth's, or the surveyed ones in the map's frame).
    const tagdb::TagDatabase truth_tags = tagdb::ReadTagDatabase(rec.tagdb_yaml);
    std::vector<BaselineFix> baselines;
    const replay::RunFolder run =
        Localize(InputsRequest(rec, "tags", (seed_dir / "run").string(), seed, options.threads), &baselines);
    // The single-tag baselines and the dual fixes the localizer took.
    std::vector<BaselineFix> fixes;
    for (const BaselineFix& f : baselines)
      if (f.method == localization::TagFixMethod::kSingle) fixes.push_back(f);
    for (const replay::FixRow& f : run.fixes) {
      if (f.method == localization::TagFixMethod::kDual && f.status == localization::TagFixStatus::kOk)
        fixes.push_back({f.t, f.method, f.map_from_base, f.tags});
    }
    for (const BaselineFix& f : fixes) {
      const bool single = f.method == localization::TagFixMethod::kSingle;
      const PathStop* stop = StopAt(rec, f.t);
      if (!stop) continue;  // Moving: timing, not the fix, would dominate.
      Eigen::Vector2d target = Eigen::Vector2d::Zero();
      for (int id : f.tags) target += truth_tags.Find(id)->map_from_tag.translation().head<2>();
      target /= static_cast<double>(f.tags.size());
      const Eigen::Vector2d camera = stop->map_from_base * camera_in_base.head<2>();
      const int distance = static_cast<int>(std::lround((camera - target).norm()));
      Errors& e = cells[{single ? "single" : "dual", distance}];
      e.x.push_back(f.map_from_base.x - stop->map_from_base.x);
      e.y.push_back(f.map_from_base.y - stop->map_from_base.y);
      e.yaw_deg.push_back(NormalizeAngle(f.map_from_base.yaw - stop->map_from_base.yaw) * kRadToDeg);
    }
  }
  return cells;
}

void Tabulate(const Cells& cells, ExperimentSummary* summary) {
  for (const auto& [key, e] : cells) {
    DistanceRow row;
    row.method = key.first;
    row.distance_m = key.second;
    row.fixes = static_cast<int>(e.x.size());
    row.rms_x_m = Rms(e.x);
    row.rms_y_m = Rms(e.y);
    row.rms_yaw_deg = Rms(e.yaw_deg);
    // The single-tag fix takes the robot's heading from the tag's measured
    // rotation, so its heading error is the tag's rotation error.
    row.rms_tag_rotation_deg = key.first == "single" ? row.rms_yaw_deg : std::nan("");
    summary->distance.push_back(row);
  }
}

void Plot(const Cells& cells, const std::string& staging_dir, ExperimentSummary* summary) {
  const std::vector<std::string> both = {"single", "dual"};
  PlotInto(DistancePlot(cells, "Fig. 19a: RMS error in x against distance", "RMS x error (mm)", &Errors::x,
                        1e3, both),
           staging_dir, "fig19a_x", &summary->files);
  PlotInto(DistancePlot(cells, "Fig. 19b: RMS error in y against distance", "RMS y error (mm)", &Errors::y,
                        1e3, both),
           staging_dir, "fig19b_y", &summary->files);
  PlotInto(DistancePlot(cells, "Fig. 19c: RMS robot heading error against distance",
                        "RMS heading error (deg)", &Errors::yaw_deg, 1.0, both),
           staging_dir, "fig19c_rotation", &summary->files);
  PlotInto(
      DistancePlot(cells, "Fig. 19d: RMS rotation error of the tag itself (what the single-tag fix inherits)",
                   "RMS tag rotation error (deg)", &Errors::yaw_deg, 1.0, {"single"}),
      staging_dir, "fig19d_tag_rotation", &summary->files);
}

void Judge(ExperimentSummary* summary) {
  // Qualitative result: dual-tag error grows less with distance than single-tag.
  const auto position = [&](const std::string& method,
                            bool nearest) -> std::optional<std::pair<int, double>> {
    std::optional<std::pair<int, double>> best;
    for (const DistanceRow& r : summary->distance) {
      if (r.method != method) continue;
      if (!best || (nearest ? r.distance_m < best->first : r.distance_m > best->first))
        best = std::make_pair(r.distance_m, std::hypot(r.rms_x_m, r.rms_y_m));
    }
    return best;
  };
  const auto sn = position("single", true), sf = position("single", false);
  const auto dn = position("dual", true), df = position("dual", false);
  std::ostringstream finding;
  bool holds = sn && sf && dn && df;
  if (holds) {
    const double single_growth = sf->second - sn->second, dual_growth = df->second - dn->second;
    holds = dual_growth < single_growth;
    finding << "dual-tag position error grows less with distance than single-tag: dual "
            << Fixed(dn->second * 1e3, 1) << " mm at " << dn->first << " m -> " << Fixed(df->second * 1e3, 1)
            << " mm at " << df->first << " m; single " << Fixed(sn->second * 1e3, 1) << " -> "
            << Fixed(sf->second * 1e3, 1) << " mm";
  } else {
    finding << "dual- and single-tag fixes were not both taken at two distances";
  }
  summary->findings.push_back((holds ? "holds: " : "DOES NOT HOLD: ") + finding.str());
  if (!holds) summary->status = ExperimentStatus::kNotReproduced;
}

void WriteResults(const ExperimentOptions& options, const fs::path& out, ExperimentSummary* summary) {
  std::ostringstream md;
  md << "# Experiment distance" << (options.fast ? " (fast)" : "")
     << ": single- vs dual-tag fix against distance\n\n"
     << InputsLine(options) << "Command: `twintag experiment distance --seeds " << options.seeds
     << (options.fast ? " --fast" : "") << (options.inputs == "pipeline" ? " --inputs pipeline" : "")
     << "`. Every tag fix taken while the robot stands (truth/stops.csv), against the true pose; distance = "
        "camera "
     << "to the tag (single) or to the pair's midpoint (dual), rounded to a metre. Single = the tag's full "
        "measured "
     << "pose (the paper's eq. 15); dual = the two tag positions only (eqs. 5-12).\n\n"
     << "| method | distance (m) | fixes | RMS x (mm) | RMS y (mm) | RMS heading (deg) | RMS tag rotation "
        "(deg) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const DistanceRow& r : summary->distance) {
    md << "| " << r.method << " | " << r.distance_m << " | " << r.fixes << " | " << Fixed(r.rms_x_m * 1e3, 1)
       << " | " << Fixed(r.rms_y_m * 1e3, 1) << " | " << Fixed(r.rms_yaw_deg, 2) << " | "
       << Fixed(r.rms_tag_rotation_deg, 2) << " |\n";
  }
  md << "\n## Findings\n\n";
  for (const std::string& f : summary->findings) md << "- " << f << "\n";
  md << "\n## Figures\n\n![x](fig19a_x.png)\n\n![y](fig19b_y.png)\n\n![heading](fig19c_rotation.png)\n\n"
     << "![tag rotation](fig19d_tag_rotation.png)\n";
  WriteStringAtomically((out / "results.md").string(), md.str());
  summary->files.push_back("results.md");
}

}  // namespace

void RunDistanceExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                           ExperimentSummary* summary) {
  const fs::path out(staging_dir);
  const Cells cells = CollectErrors(options, WorldFile(options, "distance"), out);
  if (cells.empty()) throw JobError("distance experiment: no fix was taken at any stop");
  Tabulate(cells, summary);
  Plot(cells, staging_dir, summary);
  Judge(summary);
  WriteResults(options, out, summary);
}

}  // namespace twintag::experiments
