#pragma once
// The map builder's constraint search: finished submaps near a node's
// current estimate, nearest first, searched by branch and bound and refined
// by Ceres; each match becomes a loop-closure edge.

#include <list>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "local_slam.h"
#include "pose_graph_backend.h"

namespace twintag::mapping {

// Branch-and-bound stacks for finished submaps, least recently used dropped.
class MatcherCache {
 public:
  MatcherCache(int capacity, int depth) : capacity_(capacity), depth_(depth) {}
  const FastCorrelativeMatcher& Get(int submap, const ProbabilityGrid& grid);

 private:
  using Entry = std::pair<int, std::unique_ptr<FastCorrelativeMatcher>>;
  int capacity_, depth_;
  std::list<Entry> order_;
  std::unordered_map<int, std::list<Entry>::iterator> index_;
};

struct FoundClosure {
  PoseGraphEdge edge;
  LoopClosure closure;
  // The travel (PoseGraphBackend::TravelTo) that explains how far the node's
  // estimate was from the match.
  double unapplied_travel = 0.0;
};

// A finished submap's grid frame (the local frame at its time) placed in the
// map by its anchor node's current estimate.
Pose2 MapFromGrid(const Submap& submap, const LocalSlam& local, const std::vector<Pose2>& global);
// `node`'s scan matched on a submap (refined.map_from_base is grid_from_base)
// as a loop closure from the submap's anchor.
FoundClosure ClosureOnSubmap(const Submap& submap, int node, const MatchResult& refined,
                             const LocalSlam& local, const MapBuilderOptions& options);

class LoopClosureSearch {
 public:
  explicit LoopClosureSearch(const MapBuilderOptions& options)
      : options_(options),
        cache_(options.loop.matcher_cache_size, options.loop_search.branch_and_bound_depth) {}

  // Closures for `node` against the finished submaps in its part of the
  // graph (part_of_piece: PoseGraphBackend::PartOfPiece; other parts' poses
  // are in frames of their own), each searched in a window as wide as the
  // graph lets the node's estimate have drifted from the submap. Counts each
  // submap searched and each match that fits two places.
  std::vector<FoundClosure> Search(int node, const FilteredScan& scan, const LocalSlam& local,
                                   const PoseGraphBackend& backend, const std::vector<int>& part_of_piece,
                                   MapBuildSummary* summary);

  MatcherCache& cache() { return cache_; }

 private:
  const MapBuilderOptions& options_;
  MatcherCache cache_;
};

}  // namespace twintag::mapping
