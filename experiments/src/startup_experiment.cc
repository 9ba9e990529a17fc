// The paper's Section 4.3 on our worlds: the same recording localized twice,
// by classic AMCL with a uniform global start (LiDAR only, 500-2000
// particles) and by the dual-tag start-up (a small cloud at the first tag
// pair), compared at the path points where the robot stops.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "experiment_support.h"
#include "experiments_impl.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/map_io.h"
#include "twintag/report/map_picture.h"
#include "twintag/report/run_report.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::experiments {

namespace fs = std::filesystem;

namespace {

constexpr double kCorrectM = 0.2;  // "Right": tracking within this of the truth.

struct MethodRun {
  replay::RunFolder run;
  std::optional<double> convergence_s;
  double max_error_after_m = 0.0;
  std::optional<double> first_sighting_s;
};

constexpr double kHoldS = 5.0;  // Converged: right for this long without a break.

struct Convergence {
  std::optional<double> t;         // Since the first scan.
  double max_error_after_m = 0.0;  // Worst error from then to the end of the segment.
};

// First time from which the run tracks within kCorrectM of the truth for
// kHoldS (or to the end of the segment: the first kidnap, or the end of the
// recording); later excursions are kept as max_error_after_m, not hidden.
Convergence ConvergenceOf(const replay::RunFolder& run, const Recording& rec) {
  const double segment_end =
      rec.kidnaps.empty() ? std::numeric_limits<double>::infinity() : rec.kidnaps.front().first;
  std::vector<std::pair<double, double>> errors;  // (t, error), inf when not tracking.
  for (const TimedPose2& p : run.poses) {
    if (p.t >= segment_end) break;
    const replay::DiagnosticsRow* d = replay::DiagnosticsAt(run.diagnostics, p.t);
    const std::optional<Pose2> gt = InterpolatePose(rec.truth, p.t);
    const bool tracking = d && d->state == localization::LocalizerState::kTracking && gt;
    errors.emplace_back(p.t, tracking ? std::hypot(p.pose.x - gt->x, p.pose.y - gt->y)
                                      : std::numeric_limits<double>::infinity());
  }
  Convergence c;
  for (size_t i = 0; i < errors.size() && !c.t; ++i) {
    if (!(errors[i].second < kCorrectM)) continue;
    bool holds = true;
    for (size_t j = i; j < errors.size() && errors[j].first <= errors[i].first + kHoldS; ++j)
      holds = holds && errors[j].second < kCorrectM;
    if (!holds) continue;
    c.t = errors[i].first - rec.t0;
    for (size_t j = i; j < errors.size(); ++j)
      c.max_error_after_m = std::max(c.max_error_after_m, errors[j].second);
  }
  return c;
}

std::optional<double> FirstSighting(const replay::RunFolder& run, const Recording& rec) {
  for (const replay::FixRow& f : run.fixes) {
    if (f.status == localization::TagFixStatus::kOk) return f.t - rec.t0;
  }
  return std::nullopt;
}

// The moment a path point is scored: just before the robot leaves it.
double ScoreTime(const PathStop& s) { return std::max(s.t_arrive, s.t_leave - 0.1); }

void Accumulate(const MethodRun& m, const Recording& rec, StartupMethodResult* out) {
  ++out->runs;
  if (m.convergence_s) {
    ++out->converged;
    out->convergence_s.push_back(*m.convergence_s);
    out->max_error_after_m.push_back(m.max_error_after_m);
  }
  if (m.first_sighting_s) out->first_sighting_s.push_back(*m.first_sighting_s);
  out->peak_particles_mean += m.run.summary.counts.peak_particles;
  if (out->path_points.empty()) {
    for (const PathStop& s : rec.stops) out->path_points.push_back({s.waypoint, 0, 0, 0, 0, 0, 0});
  }
  for (size_t i = 0; i < rec.stops.size() && i < out->path_points.size(); ++i) {
    PathPointResult& p = out->path_points[i];
    const double t = ScoreTime(rec.stops[i]);
    const replay::DiagnosticsRow* d = replay::DiagnosticsAt(m.run.diagnostics, t);
    const std::optional<double> e = PositionErrorAt(m.run, rec.truth, t);
    p.t_mean += t - rec.t0;
    p.var_x += d ? d->var_x : 0.0;
    p.var_y += d ? d->var_y : 0.0;
    p.particles += d ? d->particles : 0.0;
    // No estimate at all counts as "not right"; the error mean skips it.
    p.error_m += e ? *e : std::nan("");
    if (d && d->state == localization::LocalizerState::kTracking && e && *e < kCorrectM)
      p.correct_share += 1.0;
  }
}

void Finish(StartupMethodResult* r) {
  const double n = std::max(1, r->runs);
  r->peak_particles_mean /= n;
  for (PathPointResult& p : r->path_points) {
    p.t_mean /= n;
    p.var_x /= n;
    p.var_y /= n;
    p.particles /= n;
    p.error_m /= n;  // NaN if any seed had no estimate there.
    p.correct_share /= n;
  }
}

report::PlotSpec PathPointPlot(const std::vector<StartupMethodResult>& methods, const std::string& title,
                               const std::string& y_label, double PathPointResult::*field, bool log_y) {
  report::PlotSpec spec;
  spec.title = title;
  spec.x_label = "path point";
  spec.y_label = y_label;
  spec.log_y = log_y;
  const std::vector<std::string> colors = {"#c03030", "#2060c0"};
  for (size_t m = 0; m < methods.size(); ++m) {
    report::PlotSeries s;
    s.title = methods[m].method;
    s.style = report::PlotStyle::kBars;
    s.color = colors[m % colors.size()];
    const double offset = (static_cast<double>(m) - 0.5 * (methods.size() - 1)) * 0.8 / methods.size();
    for (size_t i = 0; i < methods[m].path_points.size(); ++i) {
      const double v = methods[m].path_points[i].*field;
      s.x.push_back(static_cast<double>(i) + offset);
      s.y.push_back(log_y ? std::max(v, 1e-6) : v);
    }
    spec.series.push_back(s);
  }
  if (!methods.empty()) {
    for (size_t i = 0; i < methods.front().path_points.size(); ++i)
      spec.x_categories.push_back("P" + std::to_string(i + 1));
  }
  if (log_y) spec.y_range = std::make_pair(1e-6, 1e3);
  return spec;
}

std::vector<unsigned char> SnapshotPanel(const replay::RunFolder& run, const Recording& rec,
                                         const mapping::OccupancyGrid& grid, const tagdb::TagDatabase* tags,
                                         const std::string& method) {
  std::vector<report::MapLayers> panels;
  for (size_t i = 0; i < rec.stops.size(); ++i) {
    const double t = ScoreTime(rec.stops[i]);
    // The snapshot taken for this path point: the first at or after its time.
    const replay::SnapshotFile* chosen = nullptr;
    for (const replay::SnapshotFile& s : run.snapshots) {
      if (s.t >= t - 1e-6) {
        chosen = &s;
        break;
      }
    }
    report::MapLayers layers;
    layers.grid = &grid;
    layers.tags = tags;
    layers.max_side_px = 640;
    layers.truth_pose = InterpolatePose(rec.truth, t);
    if (chosen) layers.particles = replay::ReadSnapshot(chosen->path);
    std::ostringstream caption;
    caption << method << " P" << i + 1 << ": ";
    if (chosen) {
      caption << layers.particles.size() << " particles";
    } else {
      caption << "no snapshot";
    }
    layers.caption = caption.str();
    panels.push_back(std::move(layers));
  }
  return report::RenderMapPanelPng(panels, std::min<int>(3, static_cast<int>(panels.size())));
}

std::string Summary(const StartupMethodResult& r) {
  std::ostringstream out;
  out << "| " << r.method << " | " << r.converged << "/" << r.runs << " | "
      << Fixed(Median(r.convergence_s), 1) << " | " << Fixed(Median(r.first_sighting_s), 1) << " | "
      << (r.max_error_after_m.empty()
              ? std::string("-")
              : Fixed(*std::max_element(r.max_error_after_m.begin(), r.max_error_after_m.end()), 3))
      << " | " << Fixed(r.peak_particles_mean, 0) << " |";
  if (r.kidnaps > 0) out << " " << r.kidnaps_recovered << "/" << r.kidnaps << " |";
  return out.str();
}

// A kidnap is recovered when the run is right again after the put-down.
void CountRecoveries(const MethodRun& m, const Recording& rec, StartupMethodResult* method) {
  // A kidnap is recovered when the run is right again after the put-down.
  method->kidnaps += static_cast<int>(rec.kidnaps.size());
  for (const auto& kidnap : rec.kidnaps) {
    for (const TimedPose2& p : m.run.poses) {
      if (p.t < kidnap.second) continue;
      const std::optional<Pose2> gt = InterpolatePose(rec.truth, p.t);
      const replay::DiagnosticsRow* d = replay::DiagnosticsAt(m.run.diagnostics, p.t);
      if (gt && d && d->state == localization::LocalizerState::kTracking &&
          std::hypot(p.pose.x - gt->x, p.pose.y - gt->y) < kCorrectM) {
        ++method->kidnaps_recovered;
        break;
      }
    }
  }
}

// Seed 1 also draws the particle panels and writes each method's report.
void SeedOneFigures(const MethodRun& m, const Recording& rec, const LocalizeRequest& request,
                    const StartupMethodResult* method, const fs::path& out, const fs::path& seed_dir,
                    ExperimentSummary* summary) {
  const mapping::OccupancyGrid grid = mapping::ReadMap(request.map_yaml);
  const tagdb::TagDatabase truth_tags = tagdb::ReadTagDatabase(rec.tagdb_yaml);
  const std::string name = "fig_snapshots_" + method->method + ".png";
  report::WriteBytesAtomically((out / name).string(),
                               SnapshotPanel(m.run, rec, grid, &truth_tags, method->method));
  summary->files.push_back(name);
  report::ReportOptions r;
  r.run_dir = request.out_dir;
  r.dataset_dir = rec.dataset_dir;
  r.map_yaml = request.map_yaml;
  r.tagdb_path = rec.tagdb_yaml;
  r.html_path = (seed_dir / (method->method + "_report.html")).string();
  report::WriteRunReport(r);
  summary->files.push_back("seed_1/" + method->method + "_report.html");
}

void Plot(const std::vector<StartupMethodResult>& methods, const std::string& world_title,
          const std::string& staging_dir, ExperimentSummary* summary) {
  PlotInto(PathPointPlot(methods, world_title + ": particle variance in x per path point (Figs. 14/17)",
                         "var x (m^2)", &PathPointResult::var_x, true),
           staging_dir, "fig_variance_x", &summary->files);
  PlotInto(PathPointPlot(methods, world_title + ": particle variance in y per path point (Figs. 14/17)",
                         "var y (m^2)", &PathPointResult::var_y, true),
           staging_dir, "fig_variance_y", &summary->files);
  PlotInto(PathPointPlot(methods, world_title + ": particles used per path point (Fig. 15)", "particles",
                         &PathPointResult::particles, false),
           staging_dir, "fig_particles", &summary->files);
  PlotInto(PathPointPlot(methods, world_title + ": share of seeds right (tracking, < 0.2 m) per path point",
                         "share of seeds", &PathPointResult::correct_share, false),
           staging_dir, "fig_correct", &summary->files);
}

// The paper's qualitative result, checked on these runs.
void Judge(const StartupMethodResult& classic, const StartupMethodResult& proposed,
           ExperimentSummary* summary) {
  const PathPointResult& classic_p1 = classic.path_points.front();
  const PathPointResult& proposed_p1 = proposed.path_points.front();
  const double first_sighting = Median(proposed.first_sighting_s);
  const double proposed_convergence = Median(proposed.convergence_s);
  const auto check = [&](bool ok, const std::string& text) {
    summary->findings.push_back(std::string(ok ? "holds: " : "DOES NOT HOLD: ") + text);
    if (!ok) summary->status = ExperimentStatus::kNotReproduced;
  };
  check(proposed.converged == proposed.runs,
        "the proposed start-up converged in " + std::to_string(proposed.converged) + "/" +
            std::to_string(proposed.runs) + " runs (classic " + std::to_string(classic.converged) + "/" +
            std::to_string(classic.runs) + ")");
  check(std::isfinite(proposed_convergence) && std::abs(proposed_convergence - first_sighting) < 1.0,
        "proposed converges at the first tag-pair sighting: " + Fixed(proposed_convergence, 2) +
            " s vs sighting " + Fixed(first_sighting, 2) + " s (median)");
  check(!(classic.converged == classic.runs && Median(classic.convergence_s) <= proposed_convergence),
        "classic converges later or not at all: " +
            (classic.convergence_s.empty() ? std::string("never converged")
                                           : "median " + Fixed(Median(classic.convergence_s), 1) + " s in " +
                                                 std::to_string(classic.converged) + " runs"));
  check(proposed_p1.particles < classic_p1.particles,
        "fewer particles at P1: " + Fixed(proposed_p1.particles, 0) + " vs classic " +
            Fixed(classic_p1.particles, 0));
  check(proposed_p1.correct_share >= classic_p1.correct_share && proposed_p1.correct_share == 1.0,
        "right at P1: proposed in " + Fixed(100 * proposed_p1.correct_share, 0) + "% of seeds, classic in " +
            Fixed(100 * classic_p1.correct_share, 0) + "% (classic P1 variance x " +
            Fixed(classic_p1.var_x, 3) + " m^2, y " + Fixed(classic_p1.var_y, 3) + " m^2)");
}

void WriteResults(const ExperimentOptions& options, const std::string& world_title,
                  const StartupMethodResult& classic, const StartupMethodResult& proposed,
                  const fs::path& out, ExperimentSummary* summary) {
  std::ostringstream md;
  md << "# Experiment " << world_title << ": classic AMCL vs dual-tag start-up\n\n"
     << InputsLine(options) << "Command: `twintag experiment " << options.name << " --seeds " << options.seeds
     << (options.fast ? " --fast" : "") << (options.inputs == "pipeline" ? " --inputs pipeline" : "")
     << "`. The same recording per seed, localized twice on the same map: classic = `--init global` without "
        "tags "
     << "(uniform cloud, 500-2000 particles, KLD), proposed = `--init tags` (dual-tag fix, small cloud). "
     << "Path points are the waypoints where the robot stops (truth/stops.csv), scored just before it "
        "leaves. "
     << "Right = tracking within " << kCorrectM << " m of the truth.\n\n"
     << "Converged = right for " << kHoldS
     << " s without a break (before the first kidnap); the worst error after "
     << "convergence is shown, not hidden.\n\n"
     << "| method | converged | median convergence (s) | median first tag-pair sighting (s) | worst error "
        "after convergence (m) | mean peak particles |"
     << (classic.kidnaps > 0 ? " kidnaps recovered |" : "") << "\n|---|---|---|---|---|---|"
     << (classic.kidnaps > 0 ? "---|" : "") << "\n"
     << Summary(classic) << "\n"
     << Summary(proposed) << "\n\n"
     << "Per path point (means over " << options.seeds << " seeds):\n\n"
     << "| point | t (s) | method | var x (m^2) | var y (m^2) | particles | error (m) | right |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < classic.path_points.size(); ++i) {
    for (const StartupMethodResult* m : {&classic, &proposed}) {
      const PathPointResult& p = m->path_points[i];
      md << "| P" << i + 1 << " | " << Fixed(p.t_mean, 1) << " | " << m->method << " | " << Fixed(p.var_x, 4)
         << " | " << Fixed(p.var_y, 4) << " | " << Fixed(p.particles, 0) << " | " << Fixed(p.error_m, 3)
         << " | " << Fixed(100 * p.correct_share, 0) << "% |\n";
    }
  }
  md << "\nError '-': at least one seed had no estimate there yet (classic still uninitialized).\n\n## "
        "Findings\n\n";
  for (const std::string& f : summary->findings) md << "- " << f << "\n";
  md << "\n## Figures\n\n![particles at the path points, classic](fig_snapshots_classic.png)\n\n"
     << "![particles at the path points, proposed](fig_snapshots_proposed.png)\n\n"
     << "![variance x](fig_variance_x.png)\n\n![variance y](fig_variance_y.png)\n\n"
     << "![particles](fig_particles.png)\n\n![right](fig_correct.png)\n";
  WriteStringAtomically((out / "results.md").string(), md.str());
  summary->files.push_back("results.md");
}

}  // namespace

void RunStartupExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                          ExperimentSummary* summary) {
  const std::string world = WorldFile(options, options.name);
  const fs::path out(staging_dir);
  StartupMethodResult classic, proposed;
  classic.method = "classic";
  proposed.method = "proposed";
  for (int seed = 1; seed <= options.seeds; ++seed) {
    const fs::path seed_dir = out / ("seed_" + std::to_string(seed));
    fs::create_directories(seed_dir);
    if (options.progress)
      std::fprintf(stderr, "experiment %s: seed %d of %d\n", options.name.c_str(), seed, options.seeds);
    const Recording rec = Simulate(options, world, seed, (seed_dir / "dataset").string());
    std::vector<double> snapshot_times;
    for (const PathStop& s : rec.stops) snapshot_times.push_back(ScoreTime(s));
    for (StartupMethodResult* method : {&classic, &proposed}) {
      LocalizeRequest request = InputsRequest(rec, method == &proposed ? "tags" : "global",
                                              (seed_dir / method->method).string(), seed, options.threads);
      request.snapshot_times = snapshot_times;
      request.snapshot_every = seed == 1 ? 4 : 0;  // Seed 1 also feeds the report's video and clouds.
      MethodRun m{Localize(request), {}, 0.0, {}};
      const Convergence c = ConvergenceOf(m.run, rec);
      m.convergence_s = c.t;
      m.max_error_after_m = c.max_error_after_m;
      m.first_sighting_s = FirstSighting(m.run, rec);
      Accumulate(m, rec, method);
      CountRecoveries(m, rec, method);
      if (seed == 1) SeedOneFigures(m, rec, request, method, out, seed_dir, summary);
    }
  }
  Finish(&classic);
  Finish(&proposed);
  const std::vector<StartupMethodResult> methods = {classic, proposed};
  const std::string world_title = options.name + (options.fast ? " (fast)" : "");
  Plot(methods, world_title, staging_dir, summary);
  Judge(classic, proposed, summary);
  summary->startup = methods;
  WriteResults(options, world_title, classic, proposed, out, summary);
}

}  // namespace twintag::experiments
