#include "twintag/mapping/map_builder_options.h"

#include <variant>

#include "twintag/common/config.h"

namespace twintag::mapping {
namespace {

// One key of the options file: its section, its name, the field it sets.
struct OptionKey {
  const char* section;
  const char* name;
  std::variant<double& (*)(MapBuilderOptions&), int& (*)(MapBuilderOptions&), bool& (*)(MapBuilderOptions&)>
      field;
};

// The options file's keys (docs/mapping.md), in its order.
const OptionKey kKeys[] = {
    {"filter", "min_range", [](MapBuilderOptions& o) -> double& { return o.filter.min_range_m; }},
    {"filter", "max_range", [](MapBuilderOptions& o) -> double& { return o.filter.max_range_m; }},
    {"filter", "voxel_size", [](MapBuilderOptions& o) -> double& { return o.filter.voxel_size_m; }},
    {"filter", "missing_data_ray_length",
     [](MapBuilderOptions& o) -> double& { return o.filter.missing_data_ray_length_m; }},
    {"filter", "dropout_max_run_beams",
     [](MapBuilderOptions& o) -> int& { return o.filter.dropout_max_run_beams; }},
    {"filter", "dropout_margin", [](MapBuilderOptions& o) -> double& { return o.filter.dropout_margin_m; }},
    {"grid", "resolution", [](MapBuilderOptions& o) -> double& { return o.grid.resolution_m; }},
    {"grid", "hit_probability", [](MapBuilderOptions& o) -> double& { return o.grid.hit_probability; }},
    {"grid", "miss_probability", [](MapBuilderOptions& o) -> double& { return o.grid.miss_probability; }},
    {"grid", "min_probability", [](MapBuilderOptions& o) -> double& { return o.grid.min_probability; }},
    {"grid", "max_probability", [](MapBuilderOptions& o) -> double& { return o.grid.max_probability; }},
    {"grid", "misses_keep_hits", [](MapBuilderOptions& o) -> bool& { return o.grid.misses_keep_hits; }},
    {"local_search", "linear_window",
     [](MapBuilderOptions& o) -> double& { return o.local_search.linear_window_m; }},
    {"local_search", "angular_window",
     [](MapBuilderOptions& o) -> double& { return o.local_search.angular_window_rad; }},
    {"local_search", "angular_step",
     [](MapBuilderOptions& o) -> double& { return o.local_search.angular_step_rad; }},
    {"local_search", "translation_prior_sigma",
     [](MapBuilderOptions& o) -> double& { return o.local_search.translation_prior_sigma_m; }},
    {"local_search", "rotation_prior_sigma",
     [](MapBuilderOptions& o) -> double& { return o.local_search.rotation_prior_sigma_rad; }},
    {"local_search", "min_score", [](MapBuilderOptions& o) -> double& { return o.local_search.min_score; }},
    {"local_search", "min_points", [](MapBuilderOptions& o) -> int& { return o.local_search.min_points; }},
    {"local_search", "angular_window_per_rad",
     [](MapBuilderOptions& o) -> double& { return o.local.angular_window_per_rad; }},
    {"local_search", "max_angular_window",
     [](MapBuilderOptions& o) -> double& { return o.local.max_angular_window_rad; }},
    {"local_search", "prior_turn_scale",
     [](MapBuilderOptions& o) -> double& { return o.local.prior_turn_scale_rad; }},
    {"refine", "occupied_weight", [](MapBuilderOptions& o) -> double& { return o.refine.occupied_weight; }},
    {"refine", "translation_weight",
     [](MapBuilderOptions& o) -> double& { return o.refine.translation_weight; }},
    {"refine", "rotation_weight", [](MapBuilderOptions& o) -> double& { return o.refine.rotation_weight; }},
    {"refine", "max_iterations", [](MapBuilderOptions& o) -> int& { return o.refine.max_iterations; }},
    {"refine", "hold_degenerate_ratio",
     [](MapBuilderOptions& o) -> double& { return o.refine.hold_degenerate_ratio; }},
    {"loop_search", "branch_and_bound_depth",
     [](MapBuilderOptions& o) -> int& { return o.loop_search.branch_and_bound_depth; }},
    {"loop_search", "linear_window",
     [](MapBuilderOptions& o) -> double& { return o.loop_search.linear_window_m; }},
    {"loop_search", "angular_window",
     [](MapBuilderOptions& o) -> double& { return o.loop_search.angular_window_rad; }},
    {"loop_search", "min_score", [](MapBuilderOptions& o) -> double& { return o.loop_search.min_score; }},
    {"loop_search", "min_points", [](MapBuilderOptions& o) -> int& { return o.loop_search.min_points; }},
    {"loop_search", "every_n_nodes", [](MapBuilderOptions& o) -> int& { return o.loop.every_n_nodes; }},
    {"loop_search", "max_distance", [](MapBuilderOptions& o) -> double& { return o.loop.max_distance_m; }},
    {"loop_search", "min_node_gap", [](MapBuilderOptions& o) -> int& { return o.loop.min_node_gap; }},
    {"loop_search", "max_submaps_per_node",
     [](MapBuilderOptions& o) -> int& { return o.loop.max_submaps_per_node; }},
    {"loop_search", "sigma_translation",
     [](MapBuilderOptions& o) -> double& { return o.loop.sigma_translation_m; }},
    {"loop_search", "sigma_rotation",
     [](MapBuilderOptions& o) -> double& { return o.loop.sigma_rotation_rad; }},
    {"loop_search", "max_weak_sigma_factor",
     [](MapBuilderOptions& o) -> double& { return o.loop.max_weak_sigma_factor; }},
    {"loop_search", "reject_sigmas", [](MapBuilderOptions& o) -> double& { return o.loop.reject_sigmas; }},
    {"loop_search", "window_base", [](MapBuilderOptions& o) -> double& { return o.loop.window_base_m; }},
    {"loop_search", "window_per_m", [](MapBuilderOptions& o) -> double& { return o.loop.window_per_m; }},
    {"loop_search", "travel_per_rad", [](MapBuilderOptions& o) -> double& { return o.loop.travel_per_rad; }},
    {"loop_search", "travel_unconstrained_factor",
     [](MapBuilderOptions& o) -> double& { return o.loop.travel_unconstrained_factor; }},
    {"loop_search", "ambiguity_ratio",
     [](MapBuilderOptions& o) -> double& { return o.loop.ambiguity_ratio; }},
    {"loop_search", "ambiguity_separation",
     [](MapBuilderOptions& o) -> double& { return o.loop.ambiguity_separation_m; }},
    {"loop_search", "ambiguity_separation_angle",
     [](MapBuilderOptions& o) -> double& { return o.loop.ambiguity_separation_rad; }},
    {"loop_search", "matcher_cache_size",
     [](MapBuilderOptions& o) -> int& { return o.loop.matcher_cache_size; }},
    {"submaps", "scans_per_submap", [](MapBuilderOptions& o) -> int& { return o.submaps.scans_per_submap; }},
    {"submaps", "insert_min_distance",
     [](MapBuilderOptions& o) -> double& { return o.submaps.insert_min_distance_m; }},
    {"submaps", "insert_min_angle",
     [](MapBuilderOptions& o) -> double& { return o.submaps.insert_min_angle_rad; }},
    {"pose_graph", "loop_loss_scale",
     [](MapBuilderOptions& o) -> double& { return o.pose_graph.loop_loss_scale; }},
    {"pose_graph", "max_iterations",
     [](MapBuilderOptions& o) -> int& { return o.pose_graph.max_iterations; }},
    {"pose_graph", "threads", [](MapBuilderOptions& o) -> int& { return o.pose_graph.threads; }},
    {"pose_graph", "optimize_every_n_nodes",
     [](MapBuilderOptions& o) -> int& { return o.optimize_every_n_nodes; }},
    {"pose_graph", "sequential_sigma_translation",
     [](MapBuilderOptions& o) -> double& { return o.sequential.sigma_translation_m; }},
    {"pose_graph", "sequential_sigma_translation_per_m",
     [](MapBuilderOptions& o) -> double& { return o.sequential.sigma_translation_per_m; }},
    {"pose_graph", "sequential_sigma_rotation",
     [](MapBuilderOptions& o) -> double& { return o.sequential.sigma_rotation_rad; }},
    {"pose_graph", "sequential_sigma_rotation_per_rad",
     [](MapBuilderOptions& o) -> double& { return o.sequential.sigma_rotation_per_rad; }},
    {"breaks", "enabled", [](MapBuilderOptions& o) -> bool& { return o.breaks.enabled; }},
    {"breaks", "score_ratio", [](MapBuilderOptions& o) -> double& { return o.breaks.score_ratio; }},
    {"breaks", "history_scans", [](MapBuilderOptions& o) -> int& { return o.breaks.history_scans; }},
    {"breaks", "rescue_linear_window",
     [](MapBuilderOptions& o) -> double& { return o.breaks.rescue_linear_window_m; }},
    {"breaks", "rescue_angular_window",
     [](MapBuilderOptions& o) -> double& { return o.breaks.rescue_angular_window_rad; }},
    {"breaks", "rescue_min_gain", [](MapBuilderOptions& o) -> double& { return o.breaks.rescue_min_gain; }},
    {"breaks", "confirm_scans", [](MapBuilderOptions& o) -> int& { return o.breaks.confirm_scans; }},
    {"breaks", "confirm_travel", [](MapBuilderOptions& o) -> double& { return o.breaks.confirm_travel_m; }},
    {"breaks", "confirm_turn", [](MapBuilderOptions& o) -> double& { return o.breaks.confirm_turn_rad; }},
    {"breaks", "confirm_seconds", [](MapBuilderOptions& o) -> double& { return o.breaks.confirm_seconds; }},
    {"breaks", "gap_seconds", [](MapBuilderOptions& o) -> double& { return o.breaks.gap_seconds; }},
    {"breaks", "gap_min_travel", [](MapBuilderOptions& o) -> double& { return o.breaks.gap_min_travel_m; }},
    {"breaks", "gap_min_turn", [](MapBuilderOptions& o) -> double& { return o.breaks.gap_min_turn_rad; }},
    {"join", "every_n_nodes", [](MapBuilderOptions& o) -> int& { return o.join.every_n_nodes; }},
    {"join", "max_every_n_nodes", [](MapBuilderOptions& o) -> int& { return o.join.max_every_n_nodes; }},
    {"join", "max_submaps_per_search",
     [](MapBuilderOptions& o) -> int& { return o.join.max_submaps_per_search; }},
    {"join", "max_search_points", [](MapBuilderOptions& o) -> int& { return o.join.max_search_points; }},
    {"join", "min_score", [](MapBuilderOptions& o) -> double& { return o.join.min_score; }},
    {"join", "ambiguity_ratio", [](MapBuilderOptions& o) -> double& { return o.join.ambiguity_ratio; }},
    {"join", "separation", [](MapBuilderOptions& o) -> double& { return o.join.separation_m; }},
    {"join", "separation_angle", [](MapBuilderOptions& o) -> double& { return o.join.separation_rad; }},
    {"join", "confirmations", [](MapBuilderOptions& o) -> int& { return o.join.confirmations; }},
    {"join", "agree_translation", [](MapBuilderOptions& o) -> double& { return o.join.agree_translation_m; }},
    {"join", "agree_rotation", [](MapBuilderOptions& o) -> double& { return o.join.agree_rotation_rad; }},
    {"join", "max_contradicted", [](MapBuilderOptions& o) -> double& { return o.join.max_contradicted; }},
    {"join", "contradicted_ratio", [](MapBuilderOptions& o) -> double& { return o.join.contradicted_ratio; }},
    {"join", "contradicted_floor", [](MapBuilderOptions& o) -> double& { return o.join.contradicted_floor; }},
    {"join", "wall_probability",
     [](MapBuilderOptions& o) -> double& { return o.join.contradiction.wall_probability; }},
    {"join", "wall_margin",
     [](MapBuilderOptions& o) -> double& { return o.join.contradiction.wall_margin_m; }},
    {"join", "free_probability",
     [](MapBuilderOptions& o) -> double& { return o.join.contradiction.free_probability; }},
    {"odometry_scale", "enabled", [](MapBuilderOptions& o) -> bool& { return o.odometry_scale.enabled; }},
    {"odometry_scale", "segment", [](MapBuilderOptions& o) -> double& { return o.odometry_scale.segment_m; }},
    {"odometry_scale", "max_segment_mismatch",
     [](MapBuilderOptions& o) -> double& { return o.odometry_scale.max_segment_mismatch; }},
    {"odometry_scale", "min_travel",
     [](MapBuilderOptions& o) -> double& { return o.odometry_scale.min_travel_m; }},
    {"odometry_scale", "memory", [](MapBuilderOptions& o) -> double& { return o.odometry_scale.memory_m; }},
    {"odometry_scale", "max_correction",
     [](MapBuilderOptions& o) -> double& { return o.odometry_scale.max_correction; }},
    {"odometry_scale", "apply", [](MapBuilderOptions& o) -> bool& { return o.apply_odometry_scale; }},
};

void ReadKey(const ConfigNode& node, const OptionKey& key, MapBuilderOptions* o) {
  std::visit(
      [&](auto field) {
        auto& value = field(*o);
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, double>) {
          value = node.GetDouble(key.name, value);
        } else if constexpr (std::is_same_v<T, int>) {
          value = node.GetInt(key.name, value);
        } else {
          value = node.GetBool(key.name, value);
        }
      },
      key.field);
}

}  // namespace

MapBuilderOptions ReadMapBuilderOptions(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  MapBuilderOptions o;
  const char* section = nullptr;
  for (const OptionKey& key : kKeys) {
    if (section != nullptr && std::string(section) == key.section) continue;
    section = key.section;
    const auto node = root.OptionalChild(section);
    if (!node) continue;
    for (const OptionKey& k : kKeys) {
      if (std::string(k.section) == section) ReadKey(*node, k, &o);
    }
    node->CheckAllKeysUsed();
  }
  root.CheckAllKeysUsed();
  if (const std::string why = o.Check(); !why.empty()) throw InputError({path, 0, ""}, why);
  return o;
}

}  // namespace twintag::mapping
