// The paper's Fig. 10 case: three or more tags in view. On every image with
// a multi-tag fix, the least-squares fit over all tags is compared with each
// pair's dual fix alone (the localizer logs both, tag_fixes.csv).

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "experiment_support.h"
#include "experiments_impl.h"
#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::experiments {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = kDegPerRad;

struct Errors {
  std::vector<double> position_m, yaw_deg;
};

struct Collected {
  std::map<std::string, Errors> by_method;
  std::vector<double> multi_minus_best_pair;  // Per image: position error difference.
};

// Per seed: simulate, localize on the truth with the pair baselines beside,
// and compare each image's multi-tag fix with its pairs'.
Collected CollectErrors(const ExperimentOptions& options, const std::string& world, const fs::path& out) {
  Collected c;
  std::map<std::string, Errors>& by_method = c.by_method;
  std::vector<double>& multi_minus_best_pair = c.multi_minus_best_pair;
  for (int seed = 1; seed <= options.seeds; ++seed) {
    const fs::path seed_dir = out / ("seed_" + std::to_string(seed));
    fs::create_directories(seed_dir);
    if (options.progress) std::fprintf(stderr, "experiment multitag: seed %d of %d\n", seed, options.seeds);
    const Recording rec = Simulate(options, world, seed, (seed_dir / "dataset").string());
    std::vector<BaselineFix> baselines;
    const replay::RunFolder run =
        Localize(InputsRequest(rec, "tags", (seed_dir / "run").string(), seed, options.threads), &baselines);
    // Per image (its timestamp): the multi-tag fix the localizer took, and
    // each pair's baseline.
    std::map<double, const replay::FixRow*> multi_at;
    for (const replay::FixRow& f : run.fixes) {
      if (f.status == localization::TagFixStatus::kOk && f.method == localization::TagFixMethod::kMulti)
        multi_at[f.t] = &f;
    }
    std::map<double, std::vector<const BaselineFix*>> pairs_at;
    for (const BaselineFix& f : baselines)
      if (f.method == localization::TagFixMethod::kDual) pairs_at[f.t].push_back(&f);
    for (const auto& [t, multi_row] : multi_at) {
      const BaselineFix multi_fix{t, multi_row->method, multi_row->map_from_base, multi_row->tags};
      const BaselineFix* multi = &multi_fix;
      const std::vector<const BaselineFix*>& rows = pairs_at[t];
      const std::optional<Pose2> gt = InterpolatePose(rec.truth, t);
      if (!gt) continue;
      const auto error = [&](const BaselineFix& f) {
        return std::hypot(f.map_from_base.x - gt->x, f.map_from_base.y - gt->y);
      };
      const auto yaw_error = [&](const BaselineFix& f) {
        return NormalizeAngle(f.map_from_base.yaw - gt->yaw) * kRadToDeg;
      };
      Errors& m = by_method["least squares (all tags in view)"];
      m.position_m.push_back(error(*multi));
      m.yaw_deg.push_back(yaw_error(*multi));
      double best_pair = 1e9;
      for (const BaselineFix* f : rows) {
        if (f->tags.size() != 2) continue;
        Errors& p = by_method["pair " + std::to_string(f->tags[0]) + "-" + std::to_string(f->tags[1])];
        p.position_m.push_back(error(*f));
        p.yaw_deg.push_back(yaw_error(*f));
        best_pair = std::min(best_pair, error(*f));
      }
      if (best_pair < 1e9) multi_minus_best_pair.push_back(error(*multi) - best_pair);
    }
  }
  return c;
}

struct Table {
  double best_pair_rms = 1e9, multi_rms = 1e9;
  std::vector<double> pair_rms;
};

Table Tabulate(const std::map<std::string, Errors>& by_method, ExperimentSummary* summary) {
  Table t;
  double& best_pair_rms = t.best_pair_rms;
  double& multi_rms = t.multi_rms;
  std::vector<double>& pair_rms = t.pair_rms;
  for (const auto& [name, e] : by_method) {
    MultitagRow row{name, static_cast<int>(e.position_m.size()), Rms(e.position_m), Rms(e.yaw_deg)};
    summary->multitag.push_back(row);
    if (name.rfind("pair", 0) == 0) {
      best_pair_rms = std::min(best_pair_rms, row.rms_position_m);
      pair_rms.push_back(row.rms_position_m);
    } else {
      multi_rms = std::min(multi_rms, row.rms_position_m);
    }
  }

  return t;
}

void Plot(const std::string& staging_dir, ExperimentSummary* summary) {
  report::PlotSpec position, yaw;
  position.title = "Fig. 10 case: RMS position error, least squares over all tags vs each pair alone";
  position.y_label = "RMS position error (mm)";
  yaw.title = "RMS heading error, least squares vs each pair alone";
  yaw.y_label = "RMS heading error (deg)";
  report::PlotSeries p{"fixes on the same images", {}, {}, {}, report::PlotStyle::kBars, "#2060c0"};
  report::PlotSeries y = p;
  for (size_t i = 0; i < summary->multitag.size(); ++i) {
    const MultitagRow& r = summary->multitag[i];
    // Short axis labels: "least squares" and the pairs' ids.
    const std::string label = r.method.rfind("pair ", 0) == 0 ? r.method.substr(5) : "least squares";
    position.x_categories.push_back(label);
    yaw.x_categories.push_back(label);
    p.x.push_back(static_cast<double>(i));
    p.y.push_back(r.rms_position_m * 1e3);
    y.x.push_back(static_cast<double>(i));
    y.y.push_back(r.rms_yaw_deg);
  }
  position.series = {p};
  yaw.series = {y};
  position.x_label = yaw.x_label = "all tags in view (least squares) or one pair alone";
  PlotInto(position, staging_dir, "fig10_position", &summary->files);
  PlotInto(yaw, staging_dir, "fig10_heading", &summary->files);
}

void Judge(const Collected& c, const Table& t, ExperimentSummary* summary) {
  const double median_pair = Median(t.pair_rms);
  const bool holds = t.multi_rms < t.best_pair_rms;
  std::ostringstream finding;
  finding << "least squares over all tags in view beats every pair alone: RMS " << Fixed(t.multi_rms * 1e3, 1)
          << " mm vs best pair " << Fixed(t.best_pair_rms * 1e3, 1) << " mm (median pair "
          << Fixed(median_pair * 1e3, 1)
          << " mm; per image, least squares minus the best pair of that image: median "
          << Fixed(Median(c.multi_minus_best_pair) * 1e3, 1) << " mm)";
  summary->findings.push_back((holds ? "holds: " : "DOES NOT HOLD: ") + finding.str());
  if (!holds) summary->status = ExperimentStatus::kNotReproduced;
}

void WriteResults(const ExperimentOptions& options, const fs::path& out, ExperimentSummary* summary) {
  std::ostringstream md;
  md << "# Experiment multitag" << (options.fast ? " (fast)" : "")
     << ": least squares over 3+ tags vs each pair\n\n"
     << InputsLine(options) << "Command: `twintag experiment multitag --seeds " << options.seeds
     << (options.fast ? " --fast" : "") << (options.inputs == "pipeline" ? " --inputs pipeline" : "")
     << "`. Every image with a multi-tag fix; on the same images, the dual fix of every pair of the tags in "
        "view "
     << "alone. Errors against the true pose.\n\n| method | fixes | RMS position (mm) | RMS heading (deg) |\n"
     << "|---|---|---|---|\n";
  for (const MultitagRow& r : summary->multitag) {
    md << "| " << r.method << " | " << r.fixes << " | " << Fixed(r.rms_position_m * 1e3, 1) << " | "
       << Fixed(r.rms_yaw_deg, 3) << " |\n";
  }
  md << "\n## Findings\n\n";
  for (const std::string& f : summary->findings) md << "- " << f << "\n";
  md << "\n## Figures\n\n![position](fig10_position.png)\n\n![heading](fig10_heading.png)\n";
  WriteStringAtomically((out / "results.md").string(), md.str());
  summary->files.push_back("results.md");
}

}  // namespace

void RunMultitagExperiment(const ExperimentOptions& options, const std::string& staging_dir,
                           ExperimentSummary* summary) {
  const fs::path out(staging_dir);
  const Collected collected = CollectErrors(options, WorldFile(options, "multitag"), out);
  if (collected.by_method.empty()) throw JobError("multitag experiment: no image gave a multi-tag fix");
  const Table table = Tabulate(collected.by_method, summary);
  Plot(staging_dir, summary);
  Judge(collected, table, summary);
  WriteResults(options, out, summary);
}

}  // namespace twintag::experiments
