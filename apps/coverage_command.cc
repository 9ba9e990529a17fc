#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "twintag/common/dataset.h"
#include "twintag/mapping/map_io.h"
#include "twintag/qa/coverage.h"

namespace twintag::apps {

int RunCoverage(int argc, char** argv) {
  CLI::App app{"Where a dual-tag start-up is possible: coverage.png and coverage.json", "twintag coverage"};
  std::string map_yaml, tagdb_path, dataset_dir, out_dir;
  qa::CoverageOptions options;
  app.add_option("--map", map_yaml, "map.yaml (nav2 map_server format)")->required();
  app.add_option("--tagdb", tagdb_path, "tag database (twintag-tagdb)")->required();
  app.add_option("--dataset", dataset_dir, "dataset whose camera model and mounting are used")->required();
  app.add_option("--out", out_dir, "folder for coverage.png and coverage.json")->required();
  app.add_option("--headings", options.headings, "robot headings per cell (default 36)");
  app.add_option("--stride", options.cell_stride, "evaluate every n-th map cell (default 2)");
  app.add_option("--max-range", options.max_range_m, "cap the detection range, m (default: from the image)");
  app.add_option("--min-pixels-per-cell", options.min_pixels_per_cell,
                 "usable while a tag bit spans this many pixels (default 3)");
  app.add_option("--max-view-angle", options.max_view_angle_deg,
                 "largest angle between line of sight and tag normal, deg (default 60)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("coverage", [&]() {
    if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
    const mapping::OccupancyGrid map = mapping::ReadMap(map_yaml);
    const tagdb::TagDatabase database = tagdb::ReadTagDatabase(tagdb_path);
    const Dataset dataset = Dataset::Load(dataset_dir);
    if (!dataset.camera || !dataset.info.camera) {
      throw InputError({dataset.PathOf("dataset.yaml"), 0, "camera"},
                       "the dataset has no camera: coverage needs its model and mounting");
    }
    const qa::CoverageResult result =
        qa::ComputeCoverage(map, database, *dataset.camera, dataset.info.camera->base_from_camera, options);
    qa::WriteCoverage(out_dir, map, database, options, result);
    for (const std::string& w : result.warnings)
      std::fprintf(stderr, "twintag coverage: warning: %s\n", w.c_str());
    const double share = result.free_area_m2 > 0.0 ? result.covered_area_m2 / result.free_area_m2 : 0.0;
    std::printf(
        "dual-tag start-up possible from %.1f of %.1f m2 of free space (%.1f%%), %d headings per cell, "
        "detection range up to %.1f m; %.1f s\n",
        result.covered_area_m2, result.free_area_m2, 100.0 * share, options.headings, result.max_range_m,
        result.seconds);
    for (const qa::PairCoverage& p : result.pairs) {
      std::printf("  pair %d-%d: %.1f m2\n", p.ids.first, p.ids.second, p.area_m2);
    }
    std::printf("wrote:\n  %s/coverage.png\n  %s/coverage.json\n", out_dir.c_str(), out_dir.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
