#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.h"
#include "twintag/common/dataset.h"
#include "twintag/common/progress.h"
#include "twintag/mapping/map_builder.h"
#include "twintag/mapping/map_export.h"

namespace twintag::apps {

int RunMap(int argc, char** argv) {
  CLI::App app{"Build the occupancy map (2D graph SLAM) of a dataset", "twintag map"};
  std::string dataset_dir, out, options_file;
  mapping::MapExportOptions export_options;
  bool quiet = false;
  app.add_option("dataset", dataset_dir, "dataset folder")->required();
  app.add_option("--out", out, "map folder to write")->required();
  app.add_option("--resolution", export_options.occupancy.resolution_m, "map resolution, m (default 0.05)");
  app.add_option("--min-hits", export_options.occupancy.min_hits,
                 "returns a cell needs to be occupied in the exported map (default 2; a cell with fewer is "
                 "unknown, never free)");
  app.add_option("--options", options_file, "YAML file overriding the map builder's defaults");
  app.add_flag("--overwrite", export_options.overwrite, "replace an existing output folder");
  app.add_flag("--draw-closures", export_options.draw_closures,
               "map.png: draw every accepted loop closure (default: the map and the trajectory)");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("map", [&]() {
    const mapping::MapBuilderOptions options =
        options_file.empty() ? mapping::MapBuilderOptions() : mapping::ReadMapBuilderOptions(options_file);
    const Dataset dataset = Dataset::Load(dataset_dir);
    Progress progress("mapping", static_cast<long>(dataset.scans.size()), !quiet);
    const mapping::MapBuildResult result =
        mapping::BuildMap(dataset, options, [&](long done, long) { progress.Update(done); });
    progress.Finish();
    const mapping::MapExportSummary exported = mapping::WriteMapFolder(out, dataset, result, export_options);
    const mapping::MapBuildSummary& s = result.summary;
    std::printf("mapped %s into %s\n", dataset_dir.c_str(), out.c_str());
    std::printf("  %d scans in %.1f s (%.0f scans/s), %d submaps (%.0f MB)\n", s.nodes, s.seconds,
                s.scans_per_second, s.submaps, s.submap_memory_mb);
    std::printf(
        "  local matches: %d ok (%d by the wide search, %d held along an axis the scan did not fix), %d fell "
        "back to odometry (%d did not fit)\n",
        s.local_matches_ok, s.local_matches_rescued, s.local_matches_held, s.local_matches_fallback,
        s.suspect_scans);
    std::printf("  odometry distance scale learnt from the scans: %.4f (over %.0f m they fixed)\n",
                s.odometry_scale, s.odometry_scale_travel_m);
    if (!s.gap_restarts_t.empty()) {
      std::printf(
          "  gaps in the recording the odometry crossed, misfits after them, new submaps there (no break):");
      for (double t : s.gap_restarts_t) std::printf(" t %.2f s", t);
      std::printf("\n");
    }
    if (s.breaks > 0) {
      std::printf("  breaks in the recording: %d; pieces (%d whole-submap searches):\n", s.breaks,
                  s.join_searches);
      for (size_t p = 0; p < result.pieces.size(); ++p) {
        const mapping::TrajectoryPiece& piece = result.pieces[p];
        std::printf("    piece %zu: scans %d-%d (t %.2f-%.2f s): ", p + 1, piece.first_scan, piece.last_scan,
                    dataset.scans[piece.first_scan].t, dataset.scans[piece.last_scan].t);
        switch (piece.status) {
          case mapping::TrajectoryPiece::Status::kMap:
            std::printf("the map\n");
            break;
          case mapping::TrajectoryPiece::Status::kJoined:
            std::printf("joined at scan %d (score %.2f)\n", piece.joined_at_scan, piece.join_score);
            break;
          case mapping::TrajectoryPiece::Status::kApart:
            std::printf("KEPT APART, not in the map: %s\n", piece.why.c_str());
            break;
        }
      }
    }
    std::printf(
        "  loop closures: %d searches, %d found, %d rejected after optimisation; %d optimisations; "
        "%d matches fit two places (not used)\n",
        s.loop_searches, s.loops_found, s.loops_rejected, s.optimizations, s.loops_ambiguous);
    const mapping::OccupancyIntegrationSummary& o = exported.occupancy;
    std::printf(
        "  map %d x %d cells at %.3f m (%ld occupied, %ld free) from %d scans, octree %.1f MB, export %.1f "
        "s\n",
        exported.width, exported.height, export_options.occupancy.resolution_m, o.occupied_cells,
        o.free_cells, o.scans_inserted, exported.octree_memory_mb, exported.seconds);
    std::printf(
        "  no-return rays: %ld, %ld of them stopped at an occupied cell; returns whose ray went "
        "through a wall (stopped there): %ld of %ld\n",
        o.no_return_rays, o.no_return_rays_stopped, o.return_rays_through_walls, o.returns);
    std::printf("wrote:\n  %s/trajectory.tum\n  %s/map.yaml\n  %s/map.pgm\n  %s/map.bt\n  %s/map.png\n",
                out.c_str(), out.c_str(), out.c_str(), out.c_str(), out.c_str());
    if (result.pieces.size() > 1) std::printf("  %s/pieces.csv\n", out.c_str());
    for (size_t p = 0; p < result.pieces.size(); ++p) {
      if (result.pieces[p].status == mapping::TrajectoryPiece::Status::kApart)
        std::printf("  %s/piece_%zu.tum (kept apart)\n", out.c_str(), p + 1);
    }
    return kExitOk;
  });
}

}  // namespace twintag::apps
