#pragma once
// The map builder's back end: the pose graph over every scan node,
// sequential and loop edges, and the optimisation that drops the closures the
// optimised graph disagrees with and solves again. A recording with breaks
// has pieces; pieces no loop edge joins are separate parts of the graph,
// each held by its first node.

#include <utility>
#include <vector>

#include "twintag/mapping/map_build_result.h"
#include "twintag/mapping/map_builder_options.h"

namespace twintag::mapping {

class PoseGraphBackend {
 public:
  PoseGraphBackend(const MapBuilderOptions& options, int nodes) : options_(options), global_(nodes) {}

  // The node's estimate: its local pose carried by the last optimisation.
  void AddNode(int node, const Pose2& local_from_base);
  // Sequential edge from node - 1; an odometry-only node is trusted less.
  // `constrained`: the scan fixed the motion in every direction (matched,
  // not held along a corridor), so it drifts at the scan matcher's rate.
  void AddSequentialEdge(int node, const Pose2& previous_local, const Pose2& local, bool matched,
                         bool constrained);
  // unapplied_travel: until an optimisation applies it, the closure links
  // its two nodes at this travel (TravelTo): the estimates are still as far
  // off as it found them.
  void AddLoopClosure(const PoseGraphEdge& edge, const LoopClosure& closure, double unapplied_travel = 0.0);
  // Nodes first_node.. (added so far and later) are a new piece; the
  // sequential edge into it is cut: odometry across a break means nothing.
  void StartPiece(int first_node);
  // Moves the part of the graph holding `piece` by `correction`, into the
  // frame of the part the closures added next join it to.
  void MovePart(int piece, const Pose2& correction);

  // Solves over nodes 0..last_node (whose local pose is given).
  void Optimize(int last_node, int iterations, const Pose2& last_local, MapBuildSummary* summary);

  // Travel from `node` along the graph's edges not rejected (sequential
  // edges: metres driven plus per_rad metres per radian turned, times
  // unconstrained_factor where the scan did not fix the motion; loop edges
  // the last optimisation applied: none; newer ones: their unapplied
  // travel) to the nearest node of each [first, last] range, or infinity
  // beyond max_travel: how far the estimate of `node` relative to that range
  // can have drifted.
  std::vector<double> TravelTo(int node, const std::vector<std::pair<int, int>>& ranges, double max_travel,
                               double per_rad, double unconstrained_factor) const;

  // The part of the graph each piece is in (the lowest piece in it), by the
  // loop edges not rejected.
  std::vector<int> PartOfPiece() const;
  int pieces() const { return static_cast<int>(first_node_of_piece_.size()); }
  int piece_of_node(int node) const { return piece_of_node_[node]; }
  int first_node_of_piece(int piece) const { return first_node_of_piece_[piece]; }

  const std::vector<Pose2>& global() const { return global_; }
  const std::vector<LoopClosure>& loop_closures() const { return loop_closures_; }

 private:
  const MapBuilderOptions& options_;
  std::vector<Pose2> global_;
  Pose2 global_from_local_;
  std::vector<int> piece_of_node_;
  std::vector<int> first_node_of_piece_{0};
  std::vector<PoseGraphEdge> edges_;
  // Parallel to edges_: dropped after an optimisation (or cut at a break),
  // and which closure an edge is (-1: none).
  std::vector<bool> edge_rejected_;
  std::vector<int> edge_closure_;
  std::vector<double> edge_unapplied_travel_;
  std::vector<int> sequential_edge_into_;        // Per node: its edge from node - 1 (-1: none).
  std::vector<bool> constrained_into_;           // Per node: its scan fixed the motion from node - 1.
  std::vector<std::vector<int>> loop_edges_at_;  // Per node: the loop edges touching it.
  size_t optimized_edges_ = 0;                   // Edges before this one were in the last optimisation.
  std::vector<LoopClosure> loop_closures_;
};

}  // namespace twintag::mapping
