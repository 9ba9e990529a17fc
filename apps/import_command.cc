#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "twintag/mapping/carmen_import.h"

namespace twintag::apps {

int RunImport(int argc, char** argv) {
  CLI::App app{"Import a recording into a twintag dataset", "twintag import"};
  app.require_subcommand(1);
  CLI::App* carmen = app.add_subcommand(
      "carmen", "CARMEN log (.clf/.log, optionally .gz): ODOM, FLASER, RLASER, ROBOTLASER1");
  std::string log, out, laser = "auto";
  mapping::CarmenImportOptions options;
  carmen->add_option("log", log, "the CARMEN log")->required();
  carmen->add_option("--out", out, "dataset folder to write")->required();
  carmen
      ->add_option("--laser", laser, "which laser: auto (FLASER, else ROBOTLASER1), front, rear, robotlaser")
      ->check(CLI::IsMember({"auto", "front", "rear", "robotlaser"}));
  carmen->add_flag("--skip-bad-lines", options.skip_bad_lines,
                   "warn about and count malformed lines instead of failing");
  carmen->add_option("--range-max", options.range_max_m,
                     "readings at or above this are no return (default: detect)");
  carmen->add_option("--name", options.name, "dataset name (default: the log's file name)");
  carmen->add_flag("--overwrite", options.overwrite, "replace an existing output folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (laser == "front") options.laser = mapping::CarmenLaser::kFront;
  if (laser == "rear") options.laser = mapping::CarmenLaser::kRear;
  if (laser == "robotlaser") options.laser = mapping::CarmenLaser::kRobotLaser;
  return GuardedRun("import", [&]() {
    const mapping::CarmenImportSummary s = mapping::ImportCarmen(log, out, options);
    for (const std::string& warning : s.warnings)
      std::fprintf(stderr, "warning: skipped %s\n", warning.c_str());
    std::printf("imported %s into %s\n", log.c_str(), out.c_str());
    std::printf("  %d %s scans of %d beams over %.1f s (%d out of order in the file, sorted by time)\n",
                s.scans, s.laser_message.c_str(), s.beams, s.duration_s, s.out_of_order_scans);
    std::printf("  %d odometry samples; range_max %.2f m (%ld no-return readings)\n", s.odometry_lines,
                s.range_max_m, s.no_return_readings);
    std::printf("  %d lines skipped as malformed, %d lines of other messages ignored\n", s.skipped_lines,
                s.ignored_lines);
    std::printf("wrote:\n  %s/dataset.yaml\n  %s/odom.csv\n  %s/scans.csv\n  %s/scan_odom.csv\n", out.c_str(),
                out.c_str(), out.c_str(), out.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
