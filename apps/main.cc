// twintag: one executable, one subcommand per job (COLMAP-style table).

#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  std::function<int(int, char**)> run;
};

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"simulate", "simulate a world file into a dataset with its truth", &twintag::apps::RunSimulate},
      {"import",
       "import a recording (CARMEN log; ROS 2 bag: rosbag2 folder, .mcap, .db3; ROS 1 bag) into a dataset",
       &twintag::apps::RunImport},
      {"export", "a dataset as a ROS 2 (MCAP, sqlite3) or ROS 1 bag; a tag database for apriltag_ros",
       &twintag::apps::RunExport},
      {"map", "build the occupancy map of a dataset (2D graph SLAM)", &twintag::apps::RunMap},
      {"detect", "detect AprilTags or an aprilgrid in images (sub-pixel corners, JSON, drawings)",
       &twintag::apps::RunDetect},
      {"calibrate", "camera intrinsics from aprilgrid images; the camera's mounting on a tracked rig",
       &twintag::apps::RunCalibrate},
      {"survey", "survey the AprilTags of a recording into a tag database", &twintag::apps::RunSurvey},
      {"validate", "check a map and a tag database against each other (QA)", &twintag::apps::RunValidate},
      {"coverage", "show where a dual-tag start-up is possible (coverage.png/json)",
       &twintag::apps::RunCoverage},
      {"localize", "localize a dataset on a map (dual-tag start-up + AMCL)", &twintag::apps::RunLocalize},
      {"experiment", "reproduce a paper experiment: factory, trap, distance, multitag",
       &twintag::apps::RunExperimentCommand},
      {"report", "an HTML report and a video of a localize run", &twintag::apps::RunReport},
      {"params", "list every localizer and node parameter (or write amcl.yaml, the docs page)",
       &twintag::apps::RunParams},
      {"eval", "evaluate a trajectory (SLAM relations, ATE against ground truth)", &twintag::apps::RunEval},
  };
  return commands;
}

void PrintHelp() {
  std::printf(
      "twintag %s: LiDAR + dual-AprilTag localization toolkit\n\n"
      "Usage: twintag <command> [options]   (twintag <command> --help for its options)\n\n"
      "Commands:\n",
      TWINTAG_VERSION);
  for (const Command& c : Commands()) std::printf("  %-12s %s\n", c.name, c.summary);
  std::printf(
      "  %-12s %s\n  %-12s %s\n\nExit status: 0 success, 1 the job failed, 2 bad usage or bad input.\n",
      "help", "show this help", "--version", "print the version");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintHelp();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    if (argc >= 3) {
      for (const Command& c : Commands()) {
        if (argv[2] == std::string(c.name)) {
          char help_flag[] = "--help";
          char* sub_argv[] = {argv[2], help_flag, nullptr};
          return c.run(2, sub_argv);
        }
      }
    }
    PrintHelp();
    return 0;
  }
  if (name == "--version" || name == "version") {
    std::printf("twintag %s\n", TWINTAG_VERSION);
    return 0;
  }
  for (const Command& c : Commands()) {
    if (name == c.name) return c.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "twintag: unknown command '%s' (see 'twintag help')\n", name.c_str());
  return 2;
}
