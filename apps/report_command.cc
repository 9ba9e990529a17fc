#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "time_list.h"
#include "twintag/report/run_report.h"

namespace twintag::apps {

int RunReport(int argc, char** argv) {
  CLI::App app{"One self-contained HTML report of a localize run, and/or a video of its particle cloud",
               "twintag report"};
  report::ReportOptions options;
  std::string at;
  bool quiet = false;
  app.add_option("run", options.run_dir, "run folder written by twintag localize")->required();
  app.add_option("--out", options.html_path, "HTML file to write");
  app.add_option("--video", options.video_path, "video to write: .mp4, .avi or .gif");
  app.add_option("--dataset", options.dataset_dir, "dataset (default: the run's; its ground truth is drawn)");
  app.add_option("--map", options.map_yaml, "map.yaml (default: the run's)");
  app.add_option("--tagdb", options.tagdb_path, "tag database (default: the run's)");
  app.add_option("--clouds-at", at, "T1,T2,...: show the particle snapshots nearest these times (dataset s)");
  app.add_option("--clouds", options.max_clouds,
                 "how many particle clouds when --clouds-at is not given (6)");
  app.add_option("--fps", options.video_fps, "video frames per second (8)");
  app.add_flag("--quiet", quiet, "no summary output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("report", [&]() {
    options.cloud_times = ParseTimeList(at, "--clouds-at");
    if (const std::string problem = options.Check(); !problem.empty()) throw InputError({"", 0, ""}, problem);
    const report::ReportSummary s = report::WriteRunReport(options);
    for (const std::string& w : s.warnings) std::fprintf(stderr, "twintag report: warning: %s\n", w.c_str());
    if (!quiet) {
      if (!options.html_path.empty()) {
        std::printf("wrote %s: %d plots, %d pictures (%d particle clouds)\n", options.html_path.c_str(),
                    s.plots, s.pictures, s.clouds);
      }
      if (!options.video_path.empty())
        std::printf("wrote %s: %d frames\n", options.video_path.c_str(), s.video_frames);
    }
    return kExitOk;
  });
}

}  // namespace twintag::apps
