#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "twintag/calib/aprilgrid.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/common/trajectory.h"
#include "twintag/evaluation/ate.h"
#include "twintag/evaluation/map_comparison.h"
#include "twintag/evaluation/relation_scan_check.h"
#include "twintag/evaluation/relations.h"
#include "twintag/evaluation/tag_layout.h"
#include "twintag/mapping/map_io.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::apps {

namespace {

struct AteArgs {
  std::string truth_path, estimate_path, align = "none", json_path;
};

int EvalAte(const AteArgs& a) {
  return GuardedRun("eval ate", [&]() {
    const auto truth = evaluation::ToPose2(ReadTum(a.truth_path));
    const auto estimate = evaluation::ToPose2(ReadTum(a.estimate_path));
    evaluation::AteResult r;
    try {
      r = evaluation::ComputeAte(
          truth, estimate,
          a.align == "se2" ? evaluation::AteAlignment::kSe2 : evaluation::AteAlignment::kNone);
    } catch (const std::invalid_argument& e) {
      throw InputError({a.estimate_path, 0, ""}, e.what());
    }
    std::printf("ate   %d poses matched, %d outside the truth's time span, align %s\n", r.matched,
                r.unmatched, a.align.c_str());
    std::printf("%-12s %10s %10s %10s\n", "error", "rmse", "median", "max");
    std::printf("%-12s %10.4f %10.4f %10.4f\n", "trans [m]", r.rmse_m, r.median_m, r.max_m);
    std::printf("%-12s %10.4f\n", "yaw [deg]", r.yaw_rmse_deg);
    char json[512];
    std::snprintf(json, sizeof(json),
                  "{\"matched\": %d, \"unmatched\": %d, \"align\": \"%s\", \"rmse_m\": %.6f, "
                  "\"median_m\": %.6f, \"max_m\": %.6f, \"yaw_rmse_deg\": %.6f}",
                  r.matched, r.unmatched, a.align.c_str(), r.rmse_m, r.median_m, r.max_m, r.yaw_rmse_deg);
    std::printf("%s\n", json);
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, std::string(json) + "\n");
    return kExitOk;
  });
}

// The bad free cells' bounding box in the reference frame, so that a user
// knows where to look.
void PrintWhere(const char* what, const std::vector<Eigen::Vector2d>& points_in_truth) {
  if (points_in_truth.empty()) return;
  Eigen::Vector2d lo = points_in_truth.front(), hi = lo;
  for (const Eigen::Vector2d& p : points_in_truth) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::printf("          free cells %s: x %.2f..%.2f, y %.2f..%.2f m (truth frame)\n", what, lo.x(), hi.x(),
              lo.y(), hi.y());
}

struct MapArgs {
  std::string map_dir, dataset_dir, json_path, draw_path;
  evaluation::MapComparisonOptions options;
};

int EvalMap(const MapArgs& a) {
  return GuardedRun("eval map", [&]() {
    const Dataset dataset = Dataset::Load(a.dataset_dir);
    if (!dataset.groundtruth && !dataset.groundtruth_error.empty())
      throw InputError({}, "unreadable ground truth: " + dataset.groundtruth_error);
    if (!dataset.groundtruth)
      throw InputError({a.dataset_dir, 0, "groundtruth.tum"}, "the dataset has no ground truth");
    const auto truth = evaluation::ToPose2(*dataset.groundtruth);
    const std::string trajectory_path = a.map_dir + "/trajectory.tum";
    // The map frame is wherever the robot started: the trajectory's rigid 2D
    // fit to the ground truth moves the map into the truth's frame.
    evaluation::AteResult fit;
    try {
      fit = evaluation::ComputeAte(truth, evaluation::ToPose2(ReadTum(trajectory_path)),
                                   evaluation::AteAlignment::kSe2);
    } catch (const std::invalid_argument& e) {
      throw InputError({trajectory_path, 0, ""}, e.what());
    }
    const mapping::OccupancyGrid built = mapping::ReadMap(a.map_dir + "/map.yaml");
    const mapping::OccupancyGrid reference = mapping::ReadMap(dataset.PathOf("truth/map.yaml"));
    const evaluation::MapComparison c = evaluation::CompareMaps(
        built, reference, fit.truth_from_estimate, dataset.info.laser, dataset.scans, truth, a.options);
    std::printf("map   %s against %s, tolerance %.2f m (trajectory ATE after alignment %.4f m)\n",
                a.map_dir.c_str(), dataset.PathOf("truth/map.yaml").c_str(), a.options.tolerance_m,
                fit.rmse_m);
    std::printf("precision %.4f (%ld of %ld occupied map cells near a true wall)\n", c.precision,
                c.map_near_truth, c.map_occupied);
    std::printf("recall    %.4f (%ld of %ld true wall cells the scans hit are in the map)\n", c.recall,
                c.truth_in_map, c.truth_observed);
    std::printf(
        "free      %ld cells; %ld inside an obstacle, %ld beyond the outer walls (farther than the "
        "tolerance from the true free space)\n",
        c.map_free, c.free_inside_obstacles, c.free_beyond_walls);
    PrintWhere("inside an obstacle", c.free_inside_obstacles_in_truth);
    PrintWhere("beyond the outer walls", c.free_beyond_walls_in_truth);
    char json[512];
    std::snprintf(json, sizeof(json),
                  "{\"tolerance_m\": %.3f, \"precision\": %.6f, \"recall\": %.6f, \"map_occupied\": %ld, "
                  "\"truth_observed\": %ld, \"map_free\": %ld, \"free_inside_obstacles\": %ld, "
                  "\"free_beyond_walls\": %ld, \"trajectory_ate_m\": %.6f}",
                  a.options.tolerance_m, c.precision, c.recall, c.map_occupied, c.truth_observed, c.map_free,
                  c.free_inside_obstacles, c.free_beyond_walls, fit.rmse_m);
    std::printf("%s\n", json);
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, std::string(json) + "\n");
    if (!a.draw_path.empty()) {
      evaluation::WriteMapComparisonImage(a.draw_path, built, reference, fit.truth_from_estimate, c);
      std::printf("wrote %s\n", a.draw_path.c_str());
    }
    return kExitOk;
  });
}

struct RelationsArgs {
  std::string poses_path, relations_path, json_path, dataset_dir;
  evaluation::RelationsOptions options;
  evaluation::RelationScanCheckOptions scan_check;
};

// The reference relations against the scans (relation_scan_check.h).
void PrintScanCheck(const evaluation::RelationScanCheckResult& c, const RelationsArgs& a) {
  std::printf(
      "scans       %d relations checked against %s's scans (%d farther apart than %.2f s, %d without a "
      "scan or pose, %d barely overlapping)\n",
      c.checked, a.dataset_dir.c_str(), c.beyond_gap, a.scan_check.max_gap_s, c.without_scan,
      c.too_few_pairs);
  std::printf(
      "  point-to-line residual: reference %.4f m, trajectory %.4f m; the trajectory lays the scans on "
      "each other better in %d of %d\n",
      c.reference_residual_mean_m, c.trajectory_residual_mean_m, c.trajectory_fits_better, c.checked);
  std::printf(
      "  the two scans fitted to each other (from the trajectory's relation): residual %.4f m, error "
      "against the reference %.4f m (the trajectory's %.4f m)\n",
      c.fitted_residual_mean_m, c.fitted_error_mean_m, c.trajectory_error_mean_m);
  std::printf(
      "  trajectory's error where the reference fits the scans better: %.4f m (%d), where it does not: "
      "%.4f m (%d)\n",
      c.error_where_reference_fits_better_m, c.checked - c.trajectory_fits_better,
      c.error_where_trajectory_fits_better_m, c.trajectory_fits_better);
  if (c.reference_is_odometry >= 0) {
    std::printf("  reference translations equal to the dataset's scan odometry (within %.4f m): %d of %d\n",
                a.scan_check.odometry_equal_m, c.reference_is_odometry, c.checked);
  }
}

int EvalRelations(const RelationsArgs& a) {
  return GuardedRun("eval", [&]() {
    std::vector<TimedPose2> poses;
    for (const TimedPose3& p : ReadTum(a.poses_path)) poses.push_back({p.t, Pose2::FromIsometry3(p.pose)});
    const auto reference = evaluation::ReadRelations(a.relations_path);
    const evaluation::RelationsResult r =
        evaluation::EvaluateRelations(poses, reference, a.options, a.poses_path);
    std::optional<evaluation::RelationScanCheckResult> check;  // Before any output: it can fail.
    if (!a.dataset_dir.empty()) {
      evaluation::RelationScanCheckOptions options = a.scan_check;
      options.time_tolerance_s = a.options.time_tolerance_s;
      if (!(options.max_gap_s > 0.0)) throw InputError({}, "--max-gap must be > 0 s");
      check = evaluation::CheckRelationsAgainstScans(Dataset::Load(a.dataset_dir), poses, reference, options,
                                                     a.poses_path);
    }
    std::printf("relations   %d evaluated, %d without poses\n", r.relations, r.missing);
    std::printf("%-12s %10s %10s %10s\n", "error", "mean", "std", "max");
    std::printf("%-12s %10.4f %10.4f %10.4f\n", "trans [m]", r.trans_mean_m, r.trans_std_m, r.trans_max_m);
    std::printf("%-12s %10.4f %10.4f %10.4f\n", "rot [deg]", r.rot_mean_deg, r.rot_std_deg, r.rot_max_deg);
    std::string json = r.ToJson();
    if (check) {
      PrintScanCheck(*check, a);
      json.pop_back();  // The closing brace: the check is one more field.
      json += ", \"scan_check\": " + check->ToJson() + "}";
    }
    std::printf("%s\n", json.c_str());
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, json + "\n");
    return kExitOk;
  });
}

struct TagsArgs {
  std::string surveyed_path, board_path, layout_path, json_path;
};

// Every tag of a Kalibr grid in the grid frame (its corners' centre; the
// tag's x, y along the grid's, z out of the board).
std::map<int, Eigen::Isometry3d> GridFromTags(const calib::AprilGrid& grid) {
  std::map<int, Eigen::Isometry3d> out;
  for (int id = 0; id < grid.num_tags(); ++id) {
    Eigen::Isometry3d grid_from_tag = Eigen::Isometry3d::Identity();
    grid_from_tag.translation() = 0.5 * (grid.CornerInGrid(id, 0) + grid.CornerInGrid(id, 2));
    out[id] = grid_from_tag;
  }
  return out;
}

int EvalTags(const TagsArgs& a) {
  return GuardedRun("eval tags", [&]() {
    if (a.board_path.empty() == a.layout_path.empty())
      throw InputError({"", 0, "--board"}, "give exactly one of --board GRID and --layout TAGDB");
    const tagdb::TagDatabase surveyed = tagdb::ReadTagDatabase(a.surveyed_path);
    std::map<int, Eigen::Isometry3d> layout;
    if (!a.board_path.empty()) {
      layout = GridFromTags(calib::ReadAprilGrid(a.board_path));
    } else {
      for (const tagdb::TagRecord& t : tagdb::ReadTagDatabase(a.layout_path).tags)
        layout[t.id] = t.map_from_tag;
    }
    const evaluation::TagLayoutScore r = evaluation::ScoreAgainstLayout(surveyed, layout);
    if (r.status != evaluation::TagLayoutStatus::kScored) {
      throw InputError({a.surveyed_path, 0, ""},
                       std::to_string(r.matched) + " of its tags are in the layout: at least 3 are needed");
    }
    std::printf("eval tags: %d of the layout's %d tags surveyed (%zu missing, %zu not in the layout)\n",
                r.matched, r.layout_tags, r.missing.size(), r.not_in_layout.size());
    std::printf("  centres after a rigid fit: RMS %.2f mm, max %.2f mm (tag %d)\n", 1e3 * r.centre_rms_m,
                1e3 * r.centre_max_m, r.worst_tag);
    std::printf("  with a scale: %.5f, RMS %.2f mm\n", r.scale, 1e3 * r.centre_rms_scaled_m);
    std::printf("  normals: board %.3f deg; tags RMS %.3f deg, max %.3f deg\n", r.board_normal_deg,
                r.normal_rms_deg, r.normal_max_deg);
    nlohmann::json tags = nlohmann::json::array();
    for (const evaluation::TagLayoutError& e : r.tags)
      tags.push_back({{"id", e.id}, {"centre_m", e.centre_m}, {"normal_deg", e.normal_deg}});
    const nlohmann::json j = {{"matched", r.matched},
                              {"layout_tags", r.layout_tags},
                              {"missing", r.missing},
                              {"not_in_layout", r.not_in_layout},
                              {"centre_rms_m", r.centre_rms_m},
                              {"centre_max_m", r.centre_max_m},
                              {"worst_tag", r.worst_tag},
                              {"scale", r.scale},
                              {"centre_rms_scaled_m", r.centre_rms_scaled_m},
                              {"board_normal_deg", r.board_normal_deg},
                              {"normal_rms_deg", r.normal_rms_deg},
                              {"normal_max_deg", r.normal_max_deg},
                              {"tags", tags}};
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, j.dump(1) + "\n");
    return kExitOk;
  });
}

}  // namespace

int RunEval(int argc, char** argv) {
  CLI::App app{"Evaluate a trajectory", "twintag eval"};
  app.require_subcommand(1);
  RelationsArgs rel;
  CLI::App* relations = app.add_subcommand(
      "relations", "the SLAM benchmark metric (Kuemmerle et al. 2009) against a .relations file");
  relations->add_option("--poses", rel.poses_path, "estimated trajectory (TUM), one pose per scan")
      ->required();
  relations->add_option("--relations", rel.relations_path, "reference relations (t1 t2 x y z roll pitch yaw)")
      ->required();
  relations->add_option("--json", rel.json_path, "also write the result as JSON to this file");
  relations->add_flag("--skip-missing", rel.options.skip_missing, "evaluate the relations that have poses");
  relations->add_option("--time-tolerance", rel.options.time_tolerance_s, "timestamp matching tolerance, s");
  relations->add_option(
      "--dataset", rel.dataset_dir,
      "also check the relations against this dataset's scans: how well the reference and the "
      "trajectory each lay one scan on the other");
  relations->add_option(
      "--max-gap", rel.scan_check.max_gap_s,
      "with --dataset: check relations between scans at most this far apart, s (default 1)");
  AteArgs ate_args;
  CLI::App* ate = app.add_subcommand("ate", "absolute trajectory error against ground truth (both TUM)");
  ate->add_option("truth", ate_args.truth_path, "ground truth trajectory (TUM)")->required();
  ate->add_option("estimate", ate_args.estimate_path, "estimated trajectory (TUM)")->required();
  ate->add_option("--align", ate_args.align, "none (default) or se2: rigid 2D alignment first")
      ->check(CLI::IsMember({"none", "se2"}));
  ate->add_option("--json", ate_args.json_path, "also write the result as JSON to this file");
  MapArgs map_args;
  CLI::App* map = app.add_subcommand(
      "map",
      "a built map against the simulator's truth map: occupied-cell precision and recall, free cells "
      "inside obstacles or beyond the outer walls");
  map->add_option("mapdir", map_args.map_dir, "map folder written by twintag map (map.yaml, trajectory.tum)")
      ->required();
  map->add_option("--dataset", map_args.dataset_dir,
                  "the simulated dataset it was built from (groundtruth.tum, truth/map.yaml)")
      ->required();
  map->add_option("--tolerance", map_args.options.tolerance_m, "distance tolerance in m (default 0.10)");
  map->add_option(
      "--draw", map_args.draw_path,
      "also write a PNG of the errors on the reference map (walls: black near a true wall, red "
      "not; missed true walls blue; free cells inside obstacles magenta, beyond the walls orange)");
  map->add_option("--json", map_args.json_path, "also write the result as JSON to this file");
  TagsArgs tags_args;
  CLI::App* tags = app.add_subcommand(
      "tags", "a surveyed tag database against a known layout: a Kalibr aprilgrid or a tag database");
  tags->add_option("surveyed", tags_args.surveyed_path, "tag database of `twintag survey`")->required();
  tags->add_option("--board", tags_args.board_path, "the layout: a Kalibr aprilgrid file (aprilgrid.yaml)");
  tags->add_option("--layout", tags_args.layout_path,
                   "the layout: a tag database (drawings, the simulator's truth)");
  tags->add_option("--json", tags_args.json_path, "also write the result as JSON to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (ate->parsed()) return EvalAte(ate_args);
  if (tags->parsed()) return EvalTags(tags_args);
  if (map->parsed()) return EvalMap(map_args);
  return EvalRelations(rel);
}

}  // namespace twintag::apps
