#include "twintag/report/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "base64.h"
#include "gif_writer.h"
#include "map_canvas.h"
#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"
#include "twintag/common/errors.h"
#include "twintag/common/truth_kidnaps.h"
#include "twintag/mapping/map_io.h"
#include "twintag/replay/run_folder.h"
#include "twintag/report/gnuplot.h"

namespace twintag::report {

namespace fs = std::filesystem;
using localization::LocalizerState;
using replay::DiagnosticsRow;
using replay::FixRow;
using replay::RunFolder;
using replay::SnapshotFile;

namespace {

constexpr double kRadToDeg = kDegPerRad;

struct Inputs {
  RunFolder run;
  mapping::OccupancyGrid grid;
  std::optional<tagdb::TagDatabase> tags;
  std::vector<TimedPose2> truth;  // In the map frame; empty without ground truth.
  std::vector<std::pair<double, double>> kidnaps;
};

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

std::string OrDash(const std::optional<double>& v, const char* format) {
  return v ? Format(format, *v) : "-";
}

Inputs ReadInputs(const ReportOptions& options, std::vector<std::string>* warnings) {
  Inputs in;
  in.run = replay::ReadRunFolder(options.run_dir);
  const std::string map_yaml = options.map_yaml.empty() ? in.run.summary.map_yaml : options.map_yaml;
  if (map_yaml.empty() || !fs::exists(map_yaml)) {
    throw InputError({(fs::path(options.run_dir) / "summary.json").string(), 0, "map"},
                     "the run's map '" + map_yaml + "' is not readable from here; pass --map");
  }
  in.grid = mapping::ReadMap(map_yaml);
  const std::string tagdb = options.tagdb_path.empty() ? in.run.summary.tagdb_path : options.tagdb_path;
  if (!tagdb.empty()) {
    if (!fs::exists(tagdb)) {
      if (!options.tagdb_path.empty()) throw InputError({tagdb, 0, ""}, "tag database does not exist");
      warnings->push_back("the run's tag database " + tagdb + " is not readable from here: no tags drawn");
    } else {
      in.tags = tagdb::ReadTagDatabase(tagdb);
    }
  }
  const std::string dataset = options.dataset_dir.empty() ? in.run.summary.dataset_dir : options.dataset_dir;
  if (!options.dataset_dir.empty() && !fs::is_directory(dataset))
    throw InputError({dataset, 0, ""}, "dataset folder does not exist");
  const fs::path truth_path = fs::path(dataset) / "groundtruth.tum";
  if (!dataset.empty() && fs::exists(truth_path)) {
    for (const TimedPose3& p : ReadTum(truth_path.string())) {
      const Pose2 pose = Pose2::FromIsometry3(p.pose);
      in.truth.push_back({p.t, in.run.summary.map_from_truth ? *in.run.summary.map_from_truth * pose : pose});
    }
    const fs::path kidnaps = fs::path(dataset) / "truth" / "kidnaps.csv";
    if (fs::exists(kidnaps)) {
      for (const KidnapInterval& k : ReadKidnaps(kidnaps.string()))
        in.kidnaps.emplace_back(k.t_start, k.t_end);
    }
  } else if (!dataset.empty()) {
    warnings->push_back("no ground truth in " + dataset + ": no error plots");
  }
  return in;
}

// Shaded intervals: lost (red), doubtful (orange), uninitialized (grey), kidnaps (purple).
std::vector<PlotBand> StateBands(const Inputs& in) {
  std::vector<PlotBand> bands;
  const auto& d = in.run.diagnostics;
  for (size_t i = 0; i < d.size();) {
    size_t j = i;
    while (j + 1 < d.size() && d[j + 1].state == d[i].state) ++j;
    const double end = j + 1 < d.size() ? d[j + 1].t : d[j].t;
    if (d[i].state == LocalizerState::kLost) bands.push_back({d[i].t, end, "#e04040"});
    if (d[i].state == LocalizerState::kDoubtful) bands.push_back({d[i].t, end, "#f0a030"});
    if (d[i].state == LocalizerState::kUninitialized) bands.push_back({d[i].t, end, "#a0a0a0"});
    i = j + 1;
  }
  for (const auto& [a, b] : in.kidnaps) bands.push_back({a, b, "#9050d0"});
  return bands;
}

struct Picture {
  std::string title;
  std::string caption;
  std::vector<unsigned char> png;
};

class ReportBuilder {
 public:
  ReportBuilder(const ReportOptions& options, Inputs& in, ReportSummary* summary)
      : options_(options), in_(in), summary_(summary) {
    std::string scratch = (fs::temp_directory_path() / "twintag-report-XXXXXX").string();
    if (!mkdtemp(scratch.data())) throw JobError("cannot make a scratch folder for the report");
    scratch_ = scratch;
  }
  ~ReportBuilder() {
    std::error_code ignored;
    fs::remove_all(scratch_, ignored);
  }
  ReportBuilder(const ReportBuilder&) = delete;
  ReportBuilder& operator=(const ReportBuilder&) = delete;

  std::vector<Picture> Plots() {
    std::vector<Picture> plots;
    const double t0 = in_.run.diagnostics.empty() ? 0.0 : in_.run.diagnostics.front().t;
    // The state bands, moved to the plots' axis (seconds since the first scan).
    std::vector<PlotBand> bands = StateBands(in_);
    for (PlotBand& band : bands) {
      band.x_from -= t0;
      band.x_to -= t0;
    }
    ErrorPlots(t0, bands, &plots);
    FilterPlots(t0, bands, &plots);
    FixPlots(t0, bands, &plots);
    summary_->plots = static_cast<int>(plots.size());
    return plots;
  }

  // Position and yaw error against the truth.
  void ErrorPlots(double t0, const std::vector<PlotBand>& bands, std::vector<Picture>* out) {
    std::vector<Picture>& plots = *out;
    if (!in_.truth.empty() && !in_.run.poses.empty()) {
      PlotSeries position{"position error", {}, {}, {}, PlotStyle::kLines, "#1f5fbf"};
      PlotSeries yaw{"yaw error", {}, {}, {}, PlotStyle::kLines, "#bf5f1f"};
      for (const TimedPose2& p : in_.run.poses) {
        const std::optional<Pose2> gt = InterpolatePose(in_.truth, p.t);
        if (!gt) continue;
        position.x.push_back(p.t - t0);
        position.y.push_back(std::hypot(p.pose.x - gt->x, p.pose.y - gt->y));
        yaw.x.push_back(p.t - t0);
        yaw.y.push_back(std::abs(NormalizeAngle(p.pose.yaw - gt->yaw)) * kRadToDeg);
      }
      if (!position.x.empty()) {
        PlotSpec spec;
        spec.title = "Position error against ground truth (grey: uninitialized, red: lost, purple: kidnap)";
        spec.x_label = "time since the first scan (s)";
        spec.y_label = "error (m)";
        spec.log_y = true;
        for (double& v : position.y) v = std::max(v, 1e-4);
        spec.series = {position};
        spec.bands = bands;
        plots.push_back(Render(spec, "error", "Pose error over time"));
        spec.title = "Yaw error against ground truth";
        spec.y_label = "error (deg)";
        for (double& v : yaw.y) v = std::max(v, 1e-3);
        spec.series = {yaw};
        plots.push_back(Render(spec, "yaw_error", "Yaw error over time"));
      }
    }
  }

  // Particles, their spread and the state.
  void FilterPlots(double t0, const std::vector<PlotBand>& bands, std::vector<Picture>* out) {
    std::vector<Picture>& plots = *out;
    if (!in_.run.diagnostics.empty()) {
      PlotSeries particles{"particles", {}, {}, {}, PlotStyle::kSteps, "#2a7f2a"};
      PlotSeries var_x{"var x", {}, {}, {}, PlotStyle::kLines, "#1f5fbf"};
      PlotSeries var_y{"var y", {}, {}, {}, PlotStyle::kLines, "#bf1f5f"};
      PlotSeries state{"state", {}, {}, {}, PlotStyle::kSteps, "#303030"};
      for (const DiagnosticsRow& r : in_.run.diagnostics) {
        particles.x.push_back(r.t - t0);
        particles.y.push_back(r.particles);
        if (r.particles > 0) {
          var_x.x.push_back(r.t - t0);
          var_x.y.push_back(std::max(r.var_x, 1e-8));
          var_y.x.push_back(r.t - t0);
          var_y.y.push_back(std::max(r.var_y, 1e-8));
        }
        state.x.push_back(r.t - t0);
        state.y.push_back(r.state == LocalizerState::kUninitialized ? 0
                          : r.state == LocalizerState::kTracking    ? 1
                          : r.state == LocalizerState::kDoubtful    ? 2
                                                                    : 3);
      }
      PlotSpec spec;
      spec.title = "Particles in the filter";
      spec.x_label = "time since the first scan (s)";
      spec.y_label = "particles";
      spec.series = {particles};
      spec.bands = bands;
      plots.push_back(Render(spec, "particles", "Particle count over time"));
      if (!var_x.x.empty()) {
        spec.title = "Particle variance in x and y";
        spec.y_label = "variance (m^2)";
        spec.log_y = true;
        spec.series = {var_x, var_y};
        plots.push_back(Render(spec, "spread", "Particle spread over time"));
      }
      spec = PlotSpec();
      spec.title = "State timeline: 0 uninitialized, 1 tracking, 2 doubtful, 3 lost (purple: kidnap)";
      spec.x_label = "time since the first scan (s)";
      spec.y_label = "state";
      spec.y_range = std::make_pair(-0.2, 3.2);
      spec.height_px = 200;
      spec.series = {state};
      for (const auto& [a, b] : in_.kidnaps) spec.bands.push_back({a - t0, b - t0, "#9050d0"});
      plots.push_back(Render(spec, "timeline", "State timeline"));
    }
  }

  // Tag fixes: how far each was from the truth, by what the localizer did.
  void FixPlots(double t0, const std::vector<PlotBand>& bands, std::vector<Picture>* out) {
    std::vector<Picture>& plots = *out;
    if (!in_.truth.empty()) {
      std::map<std::string, PlotSeries> by_decision;
      for (const FixRow& f : in_.run.fixes) {
        if (f.status != localization::TagFixStatus::kOk) continue;
        const std::optional<Pose2> gt = InterpolatePose(in_.truth, f.t);
        if (!gt) continue;
        PlotSeries& s = by_decision[localization::TagDecisionName(f.decision)];
        s.title = std::string(localization::TagFixMethodName(f.method)) + " fix, " +
                  localization::TagDecisionName(f.decision);
        s.style = PlotStyle::kPoints;
        s.x.push_back(f.t - t0);
        s.y.push_back(std::max(1e-4, std::hypot(f.map_from_base.x - gt->x, f.map_from_base.y - gt->y)));
      }
      if (!by_decision.empty()) {
        PlotSpec spec;
        spec.title = "Tag fixes: position error of each dual / multi-tag fix";
        spec.x_label = "time since the first scan (s)";
        spec.y_label = "error (m)";
        spec.log_y = true;
        for (auto& [name, s] : by_decision) spec.series.push_back(s);
        spec.bands = bands;
        plots.push_back(Render(spec, "fixes", "Tag fixes over time"));
      }
    }
  }

  Picture Overview() {
    MapLayers layers;
    layers.grid = &in_.grid;
    layers.tags = in_.tags ? &*in_.tags : nullptr;
    layers.truth_path = in_.truth;
    layers.estimated_path = in_.run.poses;
    layers.caption = "green: ground truth, blue: estimate, orange: tags and pairs";
    ++summary_->pictures;
    return {"Map, paths, tags and pairs", "", RenderMapPng(layers)};
  }

  std::vector<const SnapshotFile*> ChosenSnapshots() const {
    std::vector<const SnapshotFile*> chosen;
    const auto& s = in_.run.snapshots;
    if (s.empty()) return chosen;
    if (!options_.cloud_times.empty()) {
      for (double t : options_.cloud_times) {
        const auto it =
            std::min_element(s.begin(), s.end(), [&](const SnapshotFile& a, const SnapshotFile& b) {
              return std::abs(a.t - t) < std::abs(b.t - t);
            });
        chosen.push_back(&*it);
      }
    } else {
      const int n = std::min<int>(options_.max_clouds, static_cast<int>(s.size()));
      for (int i = 0; i < n; ++i) {
        chosen.push_back(&s[n == 1 ? 0 : static_cast<size_t>(i) * (s.size() - 1) / (n - 1)]);
      }
    }
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
    return chosen;
  }

  MapLayers CloudLayers(const SnapshotFile& snapshot, bool whole_paths) const {
    MapLayers layers;
    layers.grid = &in_.grid;
    layers.tags = in_.tags ? &*in_.tags : nullptr;
    layers.particles = replay::ReadSnapshot(snapshot.path);
    const auto until = [&](const std::vector<TimedPose2>& path) {
      std::vector<TimedPose2> out;
      for (const TimedPose2& p : path)
        if (whole_paths || p.t <= snapshot.t) out.push_back(p);
      return out;
    };
    layers.truth_path = until(in_.truth);
    layers.estimated_path = until(in_.run.poses);
    if (!in_.truth.empty()) layers.truth_pose = InterpolatePose(in_.truth, snapshot.t);
    const DiagnosticsRow* d = replay::DiagnosticsAt(in_.run.diagnostics, snapshot.t);
    const double t0 = in_.run.diagnostics.empty() ? 0.0 : in_.run.diagnostics.front().t;
    std::ostringstream caption;
    caption << "t = " << Format("%.1f", snapshot.t - t0) << " s, " << layers.particles.size() << " particles"
            << (d ? std::string(", ") + localization::LocalizerStateName(d->state) : "");
    layers.caption = caption.str();
    return layers;
  }

  std::vector<Picture> Clouds() {
    std::vector<Picture> clouds;
    for (const SnapshotFile* s : ChosenSnapshots()) {
      MapLayers layers = CloudLayers(*s, /*whole_paths=*/false);
      layers.max_side_px = 700;
      layers.zoom_to_particles = true;
      clouds.push_back({layers.caption, fs::path(s->path).filename().string(), RenderMapPng(layers)});
    }
    summary_->clouds = static_cast<int>(clouds.size());
    return clouds;
  }

  void WriteVideo(const std::string& path) {
    const auto& all = in_.run.snapshots;
    if (all.empty()) {
      throw InputError({options_.run_dir, 0, "snapshots"},
                       "the run has no particle snapshots to animate; localize with --snapshots every:N");
    }
    const size_t step = (all.size() + options_.max_video_frames - 1) / options_.max_video_frames;
    const std::string ext = fs::path(path).extension().string();
    const std::string tmp =
        (fs::path(path).parent_path() / ("." + fs::path(path).stem().string() + ".tmp" + ext)).string();
    std::optional<cv::VideoWriter> video;
    std::ofstream gif_stream;
    std::optional<GifWriter> gif;
    cv::Size size;
    int frames = 0;
    for (size_t i = 0; i < all.size(); i += step) {
      MapLayers layers = CloudLayers(all[i], /*whole_paths=*/false);
      layers.max_side_px = 800;
      MapCanvas canvas(in_.grid, layers.max_side_px);
      canvas.DrawLayers(layers);
      cv::Mat frame = canvas.image();
      // Encoders want even sizes.
      if (frame.cols % 2 || frame.rows % 2)
        frame = frame(cv::Rect(0, 0, frame.cols & ~1, frame.rows & ~1)).clone();
      if (frames == 0) {
        size = frame.size();
        if (ext == ".gif") {
          gif_stream.open(tmp, std::ios::binary);
          if (!gif_stream) throw JobError("cannot write " + tmp);
          gif.emplace(gif_stream, size.width, size.height, 100 / std::max(1, options_.video_fps));
        } else {
          const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                           : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
          video.emplace(tmp, fourcc, options_.video_fps, size);
          if (!video->isOpened()) {
            std::error_code ignored;
            fs::remove(tmp, ignored);
            throw JobError("this OpenCV has no encoder for " + ext + " video; ask for a .gif instead");
          }
        }
      }
      if (frame.size() != size) cv::resize(frame, frame, size);
      if (gif) gif->AddFrame(frame.data, static_cast<int>(frame.step));
      if (video) video->write(frame);
      ++frames;
    }
    if (gif) {
      gif->Finish();
      gif_stream.close();
      if (!gif_stream) throw JobError("cannot write " + tmp);
    }
    if (video) video->release();
    fs::rename(tmp, path);
    summary_->video_frames = frames;
  }

 private:
  Picture Render(const PlotSpec& spec, const std::string& name, const std::string& title) {
    const std::string png = (scratch_ / (name + ".png")).string();
    RenderPlot(spec, png, "");
    std::ifstream in(png, std::ios::binary);
    return {title, "", std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {})};
  }

  const ReportOptions& options_;
  Inputs& in_;
  ReportSummary* summary_;
  fs::path scratch_;
};

std::string Img(const Picture& p) {
  return "<figure><img alt=\"" + Escape(p.title) + "\" src=\"data:image/png;base64," + Base64(p.png) +
         "\"><figcaption>" + Escape(p.title) + (p.caption.empty() ? "" : " (" + Escape(p.caption) + ")") +
         "</figcaption></figure>\n";
}

std::string FiguresTable(const Inputs& in) {
  const replay::RunCounts& f = in.run.summary.counts;
  const evaluation::RunScore score = in.run.summary.score.value_or(evaluation::RunScore());
  std::ostringstream t;
  const auto row = [&](const std::string& name, const std::string& value) {
    t << "<tr><th>" << Escape(name) << "</th><td>" << Escape(value) << "</td></tr>\n";
  };
  t << "<table class=\"figures\">\n";
  row("start-up", NameOf(localization::kInitModeKindNames, in.run.summary.init));
  row("first fix",
      f.time_to_first_fix_s ? Format("%.2f s after the first scan", *f.time_to_first_fix_s) : "never");
  if (score.first_fix_error_m)
    row("first-fix error",
        Format("%.3f m", *score.first_fix_error_m) + Format(", %.2f deg", *score.first_fix_error_deg));
  row("ATE rmse / max", OrDash(score.ate_rmse_m, "%.3f m") + " / " + OrDash(score.ate_max_m, "%.3f m"));
  row("yaw rmse", OrDash(score.yaw_rmse_deg, "%.2f deg"));
  if (!in.truth.empty())
    row("confidently wrong", Format("%.1f s", score.confidently_wrong_s) +
                                 Format(" of %.1f s tracking", score.tracking_s) +
                                 Format(" (%.1f s above 0.2 m)", score.tracking_error_above_0_2m_s));
  if (!in.truth.empty())
    row("doubtful", Format("%.1f s", score.doubtful_s) +
                        Format(" (%.1f s of it above 0.2 m)", score.doubtful_error_above_0_2m_s));
  row("lost events", std::to_string(f.lost_events));
  row("re-localizations", std::to_string(f.relocalizations));
  row("tag fixes ok", std::to_string(f.fixes_ok) + " (" + std::to_string(f.detections) + " detections in " +
                          std::to_string(f.images) + " images)");
  row("kidnaps", std::to_string(in.kidnaps.size()));
  t << "</table>\n";
  return t.str();
}

std::string TimingsTable(const Inputs& in) {
  const replay::RunCounts& f = in.run.summary.counts;
  const double wall_time_s = in.run.summary.wall_time_s;
  const double duration =
      in.run.diagnostics.size() > 1 ? in.run.diagnostics.back().t - in.run.diagnostics.front().t : 0.0;
  std::ostringstream t;
  t << "<table class=\"figures\">\n"
    << "<tr><th>scans / filter updates</th><td>" << f.scans << " / " << f.updates << "</td></tr>\n"
    << "<tr><th>filter update</th><td>" << Format("%.3f ms median", f.update_ms_median)
    << Format(", %.3f ms max", f.update_ms_max) << "</td></tr>\n"
    << "<tr><th>peak particles</th><td>" << Format("%.0f", f.peak_particles) << "</td></tr>\n"
    << "<tr><th>wall time</th><td>" << Format("%.1f s", wall_time_s) << " for " << Format("%.1f s", duration)
    << " of recording" << (wall_time_s > 0 ? Format(" (%.1fx real time)", duration / wall_time_s) : "")
    << "</td></tr>\n"
    << "</table>\n";
  return t.str();
}

}  // namespace

std::string ReportOptions::Check() const {
  if (run_dir.empty()) return "a run folder is required";
  if (html_path.empty() && video_path.empty()) return "nothing to write: give --out and/or --video";
  if (!video_path.empty()) {
    const std::string ext = fs::path(video_path).extension().string();
    if (ext != ".mp4" && ext != ".avi" && ext != ".gif") return "--video must end in .mp4, .avi or .gif";
  }
  if (max_clouds < 1 || max_clouds > 24) return "max_clouds must be 1-24";
  if (video_fps < 1 || video_fps > 60) return "video_fps must be 1-60";
  if (max_video_frames < 1) return "max_video_frames must be >= 1";
  for (double t : cloud_times)
    if (!std::isfinite(t)) return "cloud times must be finite";
  return "";
}

ReportSummary WriteRunReport(const ReportOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) throw InputError({"", 0, ""}, problem);
  ReportSummary summary;
  Inputs in = ReadInputs(options, &summary.warnings);
  ReportBuilder builder(options, in, &summary);
  if (!options.video_path.empty()) builder.WriteVideo(options.video_path);
  if (options.html_path.empty()) return summary;

  const Picture overview = builder.Overview();
  const std::vector<Picture> clouds = builder.Clouds();
  const std::vector<Picture> plots = builder.Plots();
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>twintag run "
       << Escape(fs::path(options.run_dir).filename().string()) << "</title>\n<style>\n"
       << "body{font-family:sans-serif;margin:24px;max-width:1400px;color:#222}"
       << "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}"
       << "table.figures{border-collapse:collapse}table.figures th,table.figures td{border:1px solid #ccc;"
       << "padding:3px 8px;text-align:left}figure{display:inline-block;margin:6px;vertical-align:top}"
       << "figure img{max-width:100%;border:1px solid #ddd}.clouds figure img{width:440px}"
       << "figcaption{font-size:13px;color:#555}.warn{color:#a04000}\n</style></head>\n<body>\n"
       << "<h1>twintag localize run: " << Escape(options.run_dir) << "</h1>\n"
       << "<p>dataset <code>"
       << Escape(options.dataset_dir.empty() ? in.run.summary.dataset_dir : options.dataset_dir)
       << "</code>, map <code>"
       << Escape(options.map_yaml.empty() ? in.run.summary.map_yaml : options.map_yaml)
       << "</code>, tags <code>"
       << Escape(options.tagdb_path.empty() ? in.run.summary.tagdb_path : options.tagdb_path)
       << "</code></p>\n<h2>Key figures</h2>\n"
       << FiguresTable(in);
  for (const std::string& w : in.run.summary.warnings)
    html << "<p class=\"warn\">run warning: " << Escape(w) << "</p>\n";
  for (const std::string& w : summary.warnings) html << "<p class=\"warn\">report: " << Escape(w) << "</p>\n";
  html << "<h2>Map</h2>\n" << Img(overview) << "<h2>Particle clouds</h2>\n<div class=\"clouds\">\n";
  if (clouds.empty())
    html << "<p>No particle snapshots in this run (localize with --snapshots every:N).</p>\n";
  for (const Picture& c : clouds) html << Img(c);
  html << "</div>\n<h2>Over time</h2>\n";
  for (const Picture& p : plots) html << Img(p);
  html << "<h2>Timings</h2>\n" << TimingsTable(in);
  // Lets a headless browser (and a person) see at once that every picture decoded.
  html << "<p id=\"render-check\" data-images=\"" << (1 + clouds.size() + plots.size())
       << "\">checking pictures...</p>\n<script>\n"
       << "var errors=0;window.addEventListener('error',function(){errors++;},true);\n"
       << "window.addEventListener('load',function(){var imgs=document.images,ok=0;"
       << "for(var i=0;i<imgs.length;i++){if(imgs[i].complete&&imgs[i].naturalWidth>0)ok++;}"
       << "var p=document.getElementById('render-check');p.dataset.loaded=ok;p.dataset.errors=errors;"
       << "p.textContent='pictures decoded: '+ok+' of '+imgs.length+(errors?', errors: '+errors:'');});\n"
       << "</script>\n</body></html>\n";
  summary.pictures += static_cast<int>(clouds.size() + plots.size());
  WriteStringAtomically(options.html_path, html.str());
  return summary;
}

}  // namespace twintag::report
