#include "loop_closure_search.h"

#include <algorithm>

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
  f.edge.sigma_translation_m = options.loop_sigma_translation_m;
  f.edge.sigma_rotation_rad = options.loop_sigma_rotation_rad;
  f.closure = {node, submap.anchor_node, refined.score, false, false};
  return f;
}

std::vector<FoundClosure> LoopClosureSearch::Search(int node, const FilteredScan& scan,
                                                    const LocalSlam& local, const std::vector<Pose2>& global,
                                                    const std::vector<int>& part_of_piece, int* searches) {
  // At most loop_max_submaps_per_node candidates: bounds the cost in dense areas.
  struct Candidate {
    double distance;
    size_t submap;
    Pose2 map_from_grid;
    bool operator<(const Candidate& other) const { return distance < other.distance; }
  };
  const auto& submaps = local.submaps();
  std::vector<Candidate> candidates;
  for (size_t s = 0; s < submaps.size(); ++s) {
    const Submap& submap = *submaps[s];
    if (!submap.grid.finished() || submap.last_node > node - options_.loop_min_node_gap) continue;
    if (part_of_piece[submap.piece] != part_of_piece[local.piece()]) continue;
    const Pose2 map_from_grid = MapFromGrid(submap, local, global);
    const double distance =
        ((map_from_grid.inverse() * global[node]).translation() - submap.center_in_local).norm();
    if (distance <= options_.loop_max_distance_m) candidates.push_back({distance, s, map_from_grid});
  }
  std::sort(candidates.begin(), candidates.end());
  if (static_cast<int>(candidates.size()) > options_.loop_max_submaps_per_node)
    candidates.resize(options_.loop_max_submaps_per_node);

  std::vector<FoundClosure> found;
  for (const Candidate& candidate : candidates) {
    const Submap& submap = *submaps[candidate.submap];
    const Pose2 initial = candidate.map_from_grid.inverse() * global[node];
    ++*searches;
    const MatchResult match = cache_.Get(static_cast<int>(candidate.submap), submap.grid)
                                  .Match(scan.hits_in_base, initial, options_.loop_search);
    if (match.status != MatchStatus::kOk) continue;
    const MatchResult refined = RefineMatch(submap.grid, scan.hits_in_base, match.map_from_base,
                                            match.map_from_base, options_.refine);
    if (refined.status != MatchStatus::kOk || refined.score < options_.loop_search.min_score) continue;
    found.push_back(ClosureOnSubmap(submap, node, refined, local, options_));
  }
  return found;
}

}  // namespace twintag::mapping
