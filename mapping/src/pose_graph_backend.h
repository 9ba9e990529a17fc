#pragma once
// The map builder's back end: the pose graph over every scan node,
// sequential and loop edges, and the optimisation that drops the closures the
// optimised graph disagrees with and solves again.

#include <vector>

#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

class PoseGraphBackend {
 public:
  PoseGraphBackend(const MapBuilderOptions& options, int nodes) : options_(options), global_(nodes) {}

  // The node's estimate: its local pose carried by the last optimisation.
  void AddNode(int node, const Pose2& local_from_base);
  // Sequential edge from node - 1; an odometry-only node is trusted less.
  void AddSequentialEdge(int node, const Pose2& previous_local, const Pose2& local, bool matched);
  void AddLoopClosure(const PoseGraphEdge& edge, const LoopClosure& closure);

  // Solves over nodes 0..last_node (whose local pose is given).
  void Optimize(int last_node, int iterations, const Pose2& last_local, MapBuildSummary* summary);

  const std::vector<Pose2>& global() const { return global_; }
  const std::vector<LoopClosure>& loop_closures() const { return loop_closures_; }

 private:
  const MapBuilderOptions& options_;
  std::vector<Pose2> global_;
  Pose2 global_from_local_;
  std::vector<PoseGraphEdge> edges_;
  // Parallel to edges_: dropped after an optimisation, and which closure an edge is (-1: none).
  std::vector<bool> edge_rejected_;
  std::vector<int> edge_closure_;
  std::vector<LoopClosure> loop_closures_;
};

}  // namespace twintag::mapping
