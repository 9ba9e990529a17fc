#include "loop_closure_search.h"

#include <algorithm>
#include <cmath>

namespace twintag::mapping {

const FastCorrelativeMatcher& MatcherCache::Get(int submap, const ProbabilityGrid& grid) {
  auto it = index_.find(submap);
  if (it != index_.end()) {
    order_.splice(order_.begin(), order_, it->second);
    return *it->second->second;
  }
  order_.emplace_front(submap, std::make_unique<FastCorrelativeMatcher>(grid, depth_));
  index_[submap] = order_.begin();
  if (static_cast<int>(order_.size()) > capacity_) {
    index_.erase(order_.back().first);
    order_.pop_back();
  }
  return *order_.front().second;
}

Pose2 MapFromGrid(const Submap& submap, const LocalSlam& local, const std::vector<Pose2>& global) {
  return global[submap.anchor_node] * local.local_from_base(submap.anchor_node).inverse();
}

FoundClosure ClosureOnSubmap(const Submap& submap, int node, const MatchResult& refined,
                             const LocalSlam& local, const MapBuilderOptions& options) {
  FoundClosure f;
  f.edge.kind = PoseGraphEdge::Kind::kLoop;
  f.edge.from = submap.anchor_node;
  f.edge.to = node;
  f.edge.from_T_to = local.local_from_base(submap.anchor_node).inverse() * refined.map_from_base;
  f.edge.sigma_translation_m = options.loop.sigma_translation_m;
  f.edge.sigma_rotation_rad = options.loop.sigma_rotation_rad;
  if (options.loop.max_weak_sigma_factor > 1.0) {
    const double factor =
        refined.information_ratio > 0.0
            ? std::min(options.loop.max_weak_sigma_factor, 1.0 / std::sqrt(refined.information_ratio))
            : options.loop.max_weak_sigma_factor;
    if (factor > 1.0) {
      f.edge.sigma_weak_translation_m = factor * options.loop.sigma_translation_m;
      f.edge.weak_axis_yaw = NormalizeAngle(refined.weak_axis_yaw - refined.map_from_base.yaw);
    }
  }
  f.closure = {node, submap.anchor_node, refined.score, false, false};
  return f;
}

std::vector<FoundClosure> LoopClosureSearch::Search(int node, const FilteredScan& scan,
                                                    const LocalSlam& local, const PoseGraphBackend& backend,
                                                    const std::vector<int>& part_of_piece,
                                                    MapBuildSummary* summary) {
  // At most loop_max_submaps_per_node candidates: bounds the cost in dense areas.
  struct Candidate {
    double distance;
    size_t submap;
    Pose2 map_from_grid;
    bool operator<(const Candidate& other) const { return distance < other.distance; }
  };
  const std::vector<Pose2>& global = backend.global();
  const auto& submaps = local.submaps();
  std::vector<Candidate> candidates;
  for (size_t s = 0; s < submaps.size(); ++s) {
    const Submap& submap = *submaps[s];
    if (!submap.grid.finished() || submap.last_node > node - options_.loop.min_node_gap) continue;
    if (part_of_piece[submap.piece] != part_of_piece[local.piece()]) continue;
    const Pose2 map_from_grid = MapFromGrid(submap, local, global);
    const double distance =
        ((map_from_grid.inverse() * global[node]).translation() - submap.center_in_local).norm();
    if (distance <= options_.loop.max_distance_m) candidates.push_back({distance, s, map_from_grid});
  }
  std::sort(candidates.begin(), candidates.end());
  if (static_cast<int>(candidates.size()) > options_.loop.max_submaps_per_node)
    candidates.resize(options_.loop.max_submaps_per_node);
  if (candidates.empty()) return {};

  // The window: as far as the estimate can have drifted since the graph last
  // tied the node to the submap's scans. A wider one would let a repeated
  // structure (the next aisle of identical racks) fit as well as the truth.
  const double max_window = options_.loop_search.linear_window_m;
  std::vector<std::pair<int, int>> ranges;
  for (const Candidate& c : candidates)
    ranges.emplace_back(submaps[c.submap]->anchor_node, submaps[c.submap]->last_node);
  const double max_travel = options_.loop.window_per_m > 0.0
                                ? (max_window - options_.loop.window_base_m) / options_.loop.window_per_m
                                : 0.0;
  const std::vector<double> travel =
      max_travel > 0.0 ? backend.TravelTo(node, ranges, max_travel, options_.loop.travel_per_rad,
                                          options_.loop.travel_unconstrained_factor)
                       : std::vector<double>(ranges.size(), 0.0);

  const bool ambiguity = options_.loop.ambiguity_ratio <= 1.0;  // > 1: no runner-up searched.
  std::vector<FoundClosure> found;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Candidate& candidate = candidates[c];
    const Submap& submap = *submaps[candidate.submap];
    const Pose2 initial = candidate.map_from_grid.inverse() * global[node];
    FastMatcherOptions window = options_.loop_search;
    window.linear_window_m =
        std::min(max_window, options_.loop.window_base_m + options_.loop.window_per_m * travel[c]);
    ++summary->loop_searches;
    const RunnerUpMatch match =
        cache_.Get(static_cast<int>(candidate.submap), submap.grid)
            .MatchWithRunnerUp(
                scan.hits_in_base, initial, window, ambiguity ? options_.loop.ambiguity_separation_m : -1.0,
                ambiguity ? options_.loop.ambiguity_separation_rad : -1.0, options_.loop.ambiguity_ratio);
    if (match.best.status != MatchStatus::kOk) continue;
    if (match.has_runner_up) {
      ++summary->loops_ambiguous;
      continue;
    }
    const MatchResult refined = RefineMatch(submap.grid, scan.hits_in_base, match.best.map_from_base,
                                            match.best.map_from_base, options_.refine);
    if (refined.status != MatchStatus::kOk || refined.score < options_.loop_search.min_score) continue;
    found.push_back(ClosureOnSubmap(submap, node, refined, local, options_));
    if (options_.loop.window_per_m > 0.0) {
      // Until optimised, nodes near this one are as far off as it was; a
      // rotation error moves them by up to the search distance.
      const Pose2 offset = initial.inverse() * refined.map_from_base;
      found.back().unapplied_travel =
          (std::hypot(offset.x, offset.y) + options_.loop.max_distance_m * std::abs(offset.yaw)) /
          options_.loop.window_per_m;
    }
  }
  return found;
}

}  // namespace twintag::mapping
