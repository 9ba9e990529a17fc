#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "twintag/experiments/experiment.h"

namespace twintag::apps {

int RunExperimentCommand(int argc, char** argv) {
  CLI::App app{
      "Reproduce one of the paper's experiments on the bundled worlds: factory, trap (Section 4.3), "
      "distance (4.4), multitag (Fig. 10)",
      "twintag experiment"};
  experiments::ExperimentOptions options;
  bool quiet = false;
  app.add_option("name", options.name, "factory | trap | distance | multitag")->required();
  app.add_option("--out", options.out_dir, "folder to write (plots, results.md, the runs)")->required();
  app.add_option("--seeds", options.seeds, "repetitions with seeds 1..K (default 3)");
  app.add_option("--world", options.world_file, "world file instead of the bundled one");
  app.add_option("--threads", options.threads, "rendering and detection threads (default: all cores)");
  app.add_option("--inputs", options.inputs,
                 "truth (the simulator's map and tags, as the paper; default) | pipeline (end to end: each "
                 "recording mapped and its tags surveyed first)");
  app.add_flag("--fast", options.fast, "the worlds' fast variants (what the test suite runs)");
  app.add_flag("--overwrite", options.overwrite, "replace an existing folder");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("experiment", [&]() {
    options.progress = !quiet;
    const experiments::ExperimentSummary s = experiments::RunExperiment(options);
    std::printf("experiment %s: %s in %.0f s\n", options.name.c_str(),
                s.status == experiments::ExperimentStatus::kReproduced
                    ? "the paper's result is reproduced"
                    : "the paper's result is NOT reproduced",
                s.wall_time_s);
    for (const std::string& f : s.findings) std::printf("  %s\n", f.c_str());
    std::printf("wrote %s/results.md and %zu files\n", options.out_dir.c_str(), s.files.size());
    return s.status == experiments::ExperimentStatus::kReproduced ? kExitOk : kExitJobFailed;
  });
}

}  // namespace twintag::apps
