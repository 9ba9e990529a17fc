#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "time_list.h"
#include "twintag/replay/localize_job.h"

namespace twintag::apps {
namespace {

// --snapshots: every:N or at:T1,T2,...
void ParseSnapshots(const std::string& snapshots, replay::LocalizeOptions* options) {
  if (snapshots.rfind("at:", 0) == 0) {
    options->snapshot_times = ParseTimeList(snapshots.substr(3), "--snapshots");
    if (options->snapshot_times.empty())
      throw InputError({"", 0, "--snapshots"}, "at: needs at least one time");
  } else if (!snapshots.empty()) {
    int every = 0;
    char tail = 0;
    if (std::sscanf(snapshots.c_str(), "every:%d%c", &every, &tail) != 1 || every < 1) {
      throw InputError({"", 0, "--snapshots"},
                       "'" + snapshots + "' is not every:N with N >= 1 or at:T1,T2,...");
    }
    options->snapshot_every = every;
  }
}

// The run against the truth, when it was scored.
void PrintScore(const evaluation::RunScore& score) {
  if (score.first_fix_error_m) {
    std::printf("  truth: first-fix error %.3f m %.2f deg\n", *score.first_fix_error_m,
                *score.first_fix_error_deg);
  }
  if (score.ate_rmse_m) {
    std::printf(
        "  truth: ATE rmse %.3f m (max %.3f m), yaw rmse %.2f deg; confidently wrong %.1f s of %.1f s "
        "tracking (%.1f s above 0.2 m); doubtful %.1f s (%.1f s of it above 0.2 m)\n",
        *score.ate_rmse_m, *score.ate_max_m, *score.yaw_rmse_deg, score.confidently_wrong_s, score.tracking_s,
        score.tracking_error_above_0_2m_s, score.doubtful_s, score.doubtful_error_above_0_2m_s);
    if (score.max_error_not_degraded_m) {
      std::printf("  truth: worst error while not degraded %.3f m; degraded %.1f s",
                  *score.max_error_not_degraded_m, score.degraded_s);
      if (score.position_nees_major)
        std::printf("; position NEES %.2f major, %.2f minor axis (1 = honest)", *score.position_nees_major,
                    *score.position_nees_minor);
      std::printf("\n");
    }
    if (!score.kidnaps.empty() && score.ate_rmse_outside_kidnaps_m) {
      std::printf("  truth: ATE rmse outside kidnaps %.3f m\n", *score.ate_rmse_outside_kidnaps_m);
    }
    if (score.ate_rmse_tracking_only_m && score.doubtful_s > 0.0) {
      std::printf("  truth: ATE rmse over the poses claimed (tracking, not doubtful) %.3f m\n",
                  *score.ate_rmse_tracking_only_m);
    }
  }
  for (const evaluation::KidnapOutcome& k : score.kidnaps) {
    std::printf("  kidnap %.1f-%.1f s: detected %s, next tag fix %s, recovered %s\n", k.t_start, k.t_end,
                k.detected_t ? std::to_string(*k.detected_t).c_str() : "never",
                k.next_fix_t ? std::to_string(*k.next_fix_t).c_str() : "none",
                k.recovered_t ? std::to_string(*k.recovered_t).c_str() : "never");
  }
}

void PrintSummary(const replay::LocalizeOptions& options, const replay::LocalizeSummary& summary) {
  const replay::RunCounts& s = summary.counts;
  std::printf("localized %s on %s into %s\n", options.dataset_dir.c_str(), options.map_yaml.c_str(),
              options.out_dir.c_str());
  std::printf(
      "  %d scans (CPU %.3f ms median, %.3f ms mean, %.3f ms max per scan), %d filter updates (%.3f ms "
      "median, %.3f ms "
      "max), peak %.0f particles\n",
      s.scans, s.scan_cpu_ms_median, s.scan_cpu_ms_mean, s.scan_cpu_ms_max, s.updates, s.update_ms_median,
      s.update_ms_max, s.peak_particles);
  std::printf(
      "  %d images, %d detections; tag fixes: %d ok (%d confirmed, %d gate-rejected, %d conflicts "
      "rejected), %d not usable\n",
      s.images, s.detections, s.fixes_ok, s.confirmations, s.gate_rejections, s.conflict_rejections,
      s.fixes_not_ok);
  std::printf(
      "  initializations %d, re-localizations %d, lost %d times, doubtful %d times, filter re-seeded %d "
      "times\n",
      s.initializations, s.relocalizations, s.lost_events, s.doubtful_events, s.filter_reseeds);
  std::printf("  odometry distance scale %.4f at the end (started from %s; the scans fixed %.0f m)\n",
              s.odometry_scale, summary.odometry_scale_from.c_str(), s.odometry_scale_travel_m);
  std::printf("  the estimate carried where the scans do not fix it grew by %s\n",
              summary.covariance_growth.c_str());
  if (s.time_to_first_fix_s) std::printf("  first fix %.2f s after the first scan\n", *s.time_to_first_fix_s);
  if (summary.score) PrintScore(*summary.score);
}

}  // namespace

int RunLocalize(int argc, char** argv) {
  CLI::App app{"Localize a dataset on a map: dual-tag start-up, AMCL tracking, kidnap recovery",
               "twintag localize"};
  replay::LocalizeOptions options;
  std::string init = "tags", snapshots;
  bool quiet = false;
  app.add_option("dataset", options.dataset_dir, "dataset folder")->required();
  app.add_option("--map", options.map_yaml, "map.yaml (nav2 map_server format)")->required();
  app.add_option("--tagdb", options.tagdb_path, "tag database (twintag-tagdb); needed for --init tags");
  app.add_option("--out", options.out_dir, "run folder to write")->required();
  app.add_option("--init", init, "tags (default) | global | pose:X,Y,YAW (radians)");
  app.add_option("--params", options.params_path, "AMCL parameters (nav2 amcl.yaml names)");
  app.add_option("--seed", options.seed, "random seed (default 1)");
  app.add_option("--snapshots", snapshots,
                 "every:N writes the particles every N filter updates; at:T1,T2,... after the first scan at "
                 "or after each time (dataset seconds)");
  app.add_option("--threads", options.threads, "tag detection threads (default: all cores)");
  app.add_option("--decimate", options.detector.decimate, "AprilTag quad_decimate (default 1)");
  app.add_option(
      "--upsample", options.detector.upsample,
      "2: also search a 2x enlarged image, for tags under ~15 px across (4x the search time; default 1)");
  app.add_flag("--align-truth", options.align_truth_to_map,
               "score against ground truth moved into the map's frame (a SLAM map; uses the map folder's "
               "trajectory.tum)");
  app.add_flag("--overwrite", options.overwrite, "replace an existing run folder");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("localize", [&]() {
    const std::optional<localization::InitMode> mode = localization::ParseInitMode(init);
    if (!mode) throw InputError({"", 0, "--init"}, "'" + init + "' is not tags, global or pose:X,Y,YAW");
    options.init = *mode;
    ParseSnapshots(snapshots, &options);
    options.progress = !quiet;
    const replay::LocalizeSummary summary = replay::RunLocalization(options);
    for (const std::string& w : summary.warnings)
      std::fprintf(stderr, "twintag localize: warning: %s\n", w.c_str());
    PrintSummary(options, summary);
    std::printf("wrote:\n  %s/poses.tum\n  %s/diagnostics.csv\n  %s/tag_fixes.csv\n  %s/summary.json\n",
                options.out_dir.c_str(), options.out_dir.c_str(), options.out_dir.c_str(),
                options.out_dir.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
