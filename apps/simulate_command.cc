#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "twintag/sim/simulator.h"

namespace twintag::apps {

int RunSimulate(int argc, char** argv) {
  CLI::App app{"Simulate a world: LiDAR, odometry and camera images with the truth (map, tags, trajectory)",
               "twintag simulate"};
  sim::SimulateOptions options;
  int seed = 0;
  app.add_option("world", options.world_file, "world file (data/worlds/*.yaml)")->required();
  app.add_option("--out", options.out_dir, "dataset folder to write")->required();
  auto* seed_option = app.add_option("--seed", seed, "random seed (default: the world's seed)");
  app.add_option("--variant", options.variant, "a variant defined in the world file (e.g. fast)");
  app.add_flag("--overwrite", options.overwrite, "replace an existing output folder");
  app.add_option("--threads", options.threads, "rendering threads (0 = all cores)");
  bool no_images = false;
  app.add_flag("--no-images", no_images, "LiDAR and odometry only: skip the camera");
  bool quiet = false;
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (seed_option->count() > 0) options.seed = seed;
  options.progress = !quiet;
  options.render_images = !no_images;
  return GuardedRun("simulate", [&]() {
    const sim::SimulationSummary s = sim::RunSimulation(options);
    std::printf("simulated world '%s' (seed %d) into %s\n", s.world_name.c_str(), s.seed, s.out_dir.c_str());
    std::printf("  %.1f s of driving, %.1f m path, %d kidnap(s)\n", s.duration_s, s.path_length_m, s.kidnaps);
    std::printf("  %d odometry samples (final drift %.2f m), %d scans, %d images, %d tag sightings\n",
                s.odometry_samples, s.final_odometry_error_m, s.scans, s.images, s.tag_sightings);
    std::printf("  %d tags, %d pairs; took %.1f s\n", s.tags, s.pairs, s.wall_time_s);
    std::printf("wrote:\n");
    for (const std::string& file : s.files) std::printf("  %s/%s\n", s.out_dir.c_str(), file.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
