#include <cmath>

#include "twintag/common/config.h"
#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

namespace {

void ReadDouble(const ConfigNode& node, const std::string& key, double* value) {
  *value = node.GetDouble(key, *value);
}
void ReadInt(const ConfigNode& node, const std::string& key, int* value) {
  *value = node.GetInt(key, *value);
}

template <typename F>
void Section(const ConfigNode& root, const std::string& key, F&& read) {
  if (const auto node = root.OptionalChild(key)) {
    read(*node);
    node->CheckAllKeysUsed();
  }
}

}  // namespace

MapBuilderOptions ReadMapBuilderOptions(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  MapBuilderOptions o;
  Section(root, "filter", [&](const ConfigNode& n) {
    ReadDouble(n, "min_range", &o.filter.min_range_m);
    ReadDouble(n, "max_range", &o.filter.max_range_m);
    ReadDouble(n, "voxel_size", &o.filter.voxel_size_m);
    ReadDouble(n, "missing_data_ray_length", &o.filter.missing_data_ray_length_m);
    ReadInt(n, "dropout_max_run_beams", &o.filter.dropout_max_run_beams);
    ReadDouble(n, "dropout_margin", &o.filter.dropout_margin_m);
  });
  Section(root, "grid", [&](const ConfigNode& n) {
    ReadDouble(n, "resolution", &o.grid.resolution_m);
    ReadDouble(n, "hit_probability", &o.grid.hit_probability);
    ReadDouble(n, "miss_probability", &o.grid.miss_probability);
    ReadDouble(n, "min_probability", &o.grid.min_probability);
    ReadDouble(n, "max_probability", &o.grid.max_probability);
    o.grid.misses_keep_hits = n.GetBool("misses_keep_hits", o.grid.misses_keep_hits);
  });
  Section(root, "local_search", [&](const ConfigNode& n) {
    ReadDouble(n, "linear_window", &o.local_search.linear_window_m);
    ReadDouble(n, "angular_window", &o.local_search.angular_window_rad);
    ReadDouble(n, "angular_step", &o.local_search.angular_step_rad);
    ReadDouble(n, "translation_prior_sigma", &o.local_search.translation_prior_sigma_m);
    ReadDouble(n, "rotation_prior_sigma", &o.local_search.rotation_prior_sigma_rad);
    ReadDouble(n, "min_score", &o.local_search.min_score);
    ReadInt(n, "min_points", &o.local_search.min_points);
    ReadDouble(n, "angular_window_per_rad", &o.local_angular_window_per_rad);
    ReadDouble(n, "max_angular_window", &o.local_max_angular_window_rad);
    ReadDouble(n, "prior_turn_scale", &o.local_prior_turn_scale_rad);
  });
  Section(root, "refine", [&](const ConfigNode& n) {
    ReadDouble(n, "occupied_weight", &o.refine.occupied_weight);
    ReadDouble(n, "translation_weight", &o.refine.translation_weight);
    ReadDouble(n, "rotation_weight", &o.refine.rotation_weight);
    ReadInt(n, "max_iterations", &o.refine.max_iterations);
    ReadDouble(n, "hold_degenerate_ratio", &o.refine.hold_degenerate_ratio);
  });
  Section(root, "loop_search", [&](const ConfigNode& n) {
    ReadInt(n, "branch_and_bound_depth", &o.loop_search.branch_and_bound_depth);
    ReadDouble(n, "linear_window", &o.loop_search.linear_window_m);
    ReadDouble(n, "angular_window", &o.loop_search.angular_window_rad);
    ReadDouble(n, "min_score", &o.loop_search.min_score);
    ReadInt(n, "min_points", &o.loop_search.min_points);
    ReadInt(n, "every_n_nodes", &o.loop_closure_every_n_nodes);
    ReadDouble(n, "max_distance", &o.loop_max_distance_m);
    ReadInt(n, "min_node_gap", &o.loop_min_node_gap);
    ReadInt(n, "max_submaps_per_node", &o.loop_max_submaps_per_node);
    ReadDouble(n, "sigma_translation", &o.loop_sigma_translation_m);
    ReadDouble(n, "sigma_rotation", &o.loop_sigma_rotation_rad);
    ReadDouble(n, "max_weak_sigma_factor", &o.loop_max_weak_sigma_factor);
    ReadDouble(n, "reject_sigmas", &o.loop_reject_sigmas);
    ReadDouble(n, "window_base", &o.loop_window_base_m);
    ReadDouble(n, "window_per_m", &o.loop_window_per_m);
    ReadDouble(n, "travel_per_rad", &o.loop_travel_per_rad);
    ReadDouble(n, "travel_unconstrained_factor", &o.loop_travel_unconstrained_factor);
    ReadDouble(n, "ambiguity_ratio", &o.loop_ambiguity_ratio);
    ReadDouble(n, "ambiguity_separation", &o.loop_ambiguity_separation_m);
    ReadDouble(n, "ambiguity_separation_angle", &o.loop_ambiguity_separation_rad);
    ReadInt(n, "matcher_cache_size", &o.matcher_cache_size);
  });
  Section(root, "submaps", [&](const ConfigNode& n) {
    ReadInt(n, "scans_per_submap", &o.scans_per_submap);
    ReadDouble(n, "insert_min_distance", &o.insert_min_distance_m);
    ReadDouble(n, "insert_min_angle", &o.insert_min_angle_rad);
  });
  Section(root, "pose_graph", [&](const ConfigNode& n) {
    ReadDouble(n, "loop_loss_scale", &o.pose_graph.loop_loss_scale);
    ReadInt(n, "max_iterations", &o.pose_graph.max_iterations);
    ReadInt(n, "threads", &o.pose_graph.threads);
    ReadInt(n, "optimize_every_n_nodes", &o.optimize_every_n_nodes);
    ReadDouble(n, "sequential_sigma_translation", &o.sequential_sigma_translation_m);
    ReadDouble(n, "sequential_sigma_translation_per_m", &o.sequential_sigma_translation_per_m);
    ReadDouble(n, "sequential_sigma_rotation", &o.sequential_sigma_rotation_rad);
    ReadDouble(n, "sequential_sigma_rotation_per_rad", &o.sequential_sigma_rotation_per_rad);
  });
  Section(root, "breaks", [&](const ConfigNode& n) {
    o.breaks.enabled = n.GetBool("enabled", o.breaks.enabled);
    ReadDouble(n, "score_ratio", &o.breaks.score_ratio);
    ReadInt(n, "history_scans", &o.breaks.history_scans);
    ReadDouble(n, "rescue_linear_window", &o.breaks.rescue_linear_window_m);
    ReadDouble(n, "rescue_angular_window", &o.breaks.rescue_angular_window_rad);
    ReadDouble(n, "rescue_min_gain", &o.breaks.rescue_min_gain);
    ReadInt(n, "confirm_scans", &o.breaks.confirm_scans);
    ReadDouble(n, "confirm_travel", &o.breaks.confirm_travel_m);
    ReadDouble(n, "confirm_turn", &o.breaks.confirm_turn_rad);
    ReadDouble(n, "confirm_seconds", &o.breaks.confirm_seconds);
    ReadDouble(n, "gap_seconds", &o.breaks.gap_seconds);
    ReadDouble(n, "gap_min_travel", &o.breaks.gap_min_travel_m);
    ReadDouble(n, "gap_min_turn", &o.breaks.gap_min_turn_rad);
  });
  Section(root, "join", [&](const ConfigNode& n) {
    ReadInt(n, "every_n_nodes", &o.join.every_n_nodes);
    ReadInt(n, "max_every_n_nodes", &o.join.max_every_n_nodes);
    ReadInt(n, "max_submaps_per_search", &o.join.max_submaps_per_search);
    ReadInt(n, "max_search_points", &o.join.max_search_points);
    ReadDouble(n, "min_score", &o.join.min_score);
    ReadDouble(n, "ambiguity_ratio", &o.join.ambiguity_ratio);
    ReadDouble(n, "separation", &o.join.separation_m);
    ReadDouble(n, "separation_angle", &o.join.separation_rad);
    ReadInt(n, "confirmations", &o.join.confirmations);
    ReadDouble(n, "agree_translation", &o.join.agree_translation_m);
    ReadDouble(n, "agree_rotation", &o.join.agree_rotation_rad);
    ReadDouble(n, "max_contradicted", &o.join.max_contradicted);
    ReadDouble(n, "contradicted_ratio", &o.join.contradicted_ratio);
    ReadDouble(n, "contradicted_floor", &o.join.contradicted_floor);
    ReadDouble(n, "wall_probability", &o.join.contradiction.wall_probability);
    ReadDouble(n, "wall_margin", &o.join.contradiction.wall_margin_m);
    ReadDouble(n, "free_probability", &o.join.contradiction.free_probability);
  });
  Section(root, "odometry_scale", [&](const ConfigNode& n) {
    o.odometry_scale.enabled = n.GetBool("enabled", o.odometry_scale.enabled);
    ReadDouble(n, "segment", &o.odometry_scale.segment_m);
    ReadDouble(n, "max_segment_mismatch", &o.odometry_scale.max_segment_mismatch);
    ReadDouble(n, "min_travel", &o.odometry_scale.min_travel_m);
    ReadDouble(n, "memory", &o.odometry_scale.memory_m);
    ReadDouble(n, "max_correction", &o.odometry_scale.max_correction);
    o.apply_odometry_scale = n.GetBool("apply", o.apply_odometry_scale);
  });
  root.CheckAllKeysUsed();
  if (const std::string why = o.Check(); !why.empty()) throw InputError({path, 0, ""}, why);
  return o;
}

}  // namespace twintag::mapping
