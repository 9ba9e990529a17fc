#include "pose_graph_backend.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace twintag::mapping {

void PoseGraphBackend::AddNode(int node, const Pose2& local_from_base) {
  global_[node] = global_from_local_ * local_from_base;
  piece_of_node_.push_back(pieces() - 1);
  sequential_edge_into_.push_back(-1);
  constrained_into_.push_back(false);
  loop_edges_at_.emplace_back();
}

void PoseGraphBackend::AddSequentialEdge(int node, const Pose2& previous_local, const Pose2& local,
                                         bool matched, bool constrained) {
  constrained_into_[node] = constrained;
  PoseGraphEdge edge;
  edge.from = node - 1;
  edge.to = node;
  edge.from_T_to = previous_local.inverse() * local;
  const double d = std::hypot(edge.from_T_to.x, edge.from_T_to.y);
  edge.sigma_translation_m =
      options_.sequential.sigma_translation_m + options_.sequential.sigma_translation_per_m * d;
  edge.sigma_rotation_rad = options_.sequential.sigma_rotation_rad +
                            options_.sequential.sigma_rotation_per_rad * std::abs(edge.from_T_to.yaw);
  if (!matched) {
    edge.sigma_translation_m *= 3.0;
    edge.sigma_rotation_rad *= 3.0;
  }
  sequential_edge_into_[node] = static_cast<int>(edges_.size());
  edges_.push_back(edge);
  edge_rejected_.push_back(false);
  edge_closure_.push_back(-1);
  edge_unapplied_travel_.push_back(0.0);
}

void PoseGraphBackend::AddLoopClosure(const PoseGraphEdge& edge, const LoopClosure& closure,
                                      double unapplied_travel) {
  loop_edges_at_[edge.from].push_back(static_cast<int>(edges_.size()));
  loop_edges_at_[edge.to].push_back(static_cast<int>(edges_.size()));
  edges_.push_back(edge);
  edge_rejected_.push_back(false);
  edge_closure_.push_back(static_cast<int>(loop_closures_.size()));
  edge_unapplied_travel_.push_back(unapplied_travel);
  loop_closures_.push_back(closure);
}

void PoseGraphBackend::StartPiece(int first_node) {
  const int piece = pieces();
  first_node_of_piece_.push_back(first_node);
  for (int k = first_node; k < static_cast<int>(piece_of_node_.size()); ++k) piece_of_node_[k] = piece;
  if (first_node < static_cast<int>(sequential_edge_into_.size()) && sequential_edge_into_[first_node] >= 0)
    edge_rejected_[sequential_edge_into_[first_node]] = true;
  // Closures found for the new piece's first scans before the break was
  // confirmed searched around a pose carried across it: they may not join
  // the pieces (the join search's stricter test does).
  for (size_t k = 0; k < edges_.size(); ++k) {
    if (edges_[k].kind != PoseGraphEdge::Kind::kLoop || edge_rejected_[k]) continue;
    if ((edges_[k].from < first_node) == (edges_[k].to < first_node)) continue;
    edge_rejected_[k] = true;
    loop_closures_[edge_closure_[k]].rejected = true;
  }
}

std::vector<double> PoseGraphBackend::TravelTo(int node, const std::vector<std::pair<int, int>>& ranges,
                                               double max_travel, double per_rad,
                                               double unconstrained_factor) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> out(ranges.size(), kInfinity);
  const int nodes = static_cast<int>(sequential_edge_into_.size());
  std::vector<double> travel(nodes, kInfinity);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  travel[node] = 0.0;
  open.push({0.0, node});
  size_t resolved = 0;
  auto relax = [&](int to, double t) {
    if (t < travel[to] && t <= max_travel) {
      travel[to] = t;
      open.push({t, to});
    }
  };
  auto sequential_cost = [&](int into) {  // The edge into node `into`.
    const Pose2& d = edges_[sequential_edge_into_[into]].from_T_to;
    return (std::hypot(d.x, d.y) + per_rad * std::abs(d.yaw)) *
           (constrained_into_[into] ? 1.0 : unconstrained_factor);
  };
  // Dijkstra, stopped once every range has its nearest node.
  while (!open.empty() && resolved < ranges.size()) {
    const auto [t, k] = open.top();
    open.pop();
    if (t > travel[k]) continue;
    for (size_t r = 0; r < ranges.size(); ++r) {
      if (out[r] == kInfinity && k >= ranges[r].first && k <= ranges[r].second) {
        out[r] = t;
        ++resolved;
      }
    }
    if (const int e = sequential_edge_into_[k]; e >= 0 && !edge_rejected_[e])
      relax(k - 1, t + sequential_cost(k));
    if (k + 1 < nodes) {
      if (const int e = sequential_edge_into_[k + 1]; e >= 0 && !edge_rejected_[e])
        relax(k + 1, t + sequential_cost(k + 1));
    }
    for (int e : loop_edges_at_[k]) {
      if (edge_rejected_[e]) continue;
      // A closure the last optimisation applied ties the estimates; a newer
      // one only says how far off they were when it was found.
      const double cost = static_cast<size_t>(e) < optimized_edges_ ? 0.0 : edge_unapplied_travel_[e];
      relax(edges_[e].from == k ? edges_[e].to : edges_[e].from, t + cost);
    }
  }
  return out;
}

std::vector<int> PoseGraphBackend::PartOfPiece() const {
  if (pieces() == 1) return {0};  // No break: no need to walk the edges.
  std::vector<int> root(pieces());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int p) {
    while (root[p] != p) p = root[p] = root[root[p]];
    return p;
  };
  for (size_t k = 0; k < edges_.size(); ++k) {
    if (edge_rejected_[k] || edges_[k].kind != PoseGraphEdge::Kind::kLoop) continue;
    const int a = find(piece_of_node_[edges_[k].from]), b = find(piece_of_node_[edges_[k].to]);
    if (a != b) root[std::max(a, b)] = std::min(a, b);  // The lowest piece names the part.
  }
  for (int p = 0; p < pieces(); ++p) root[p] = find(p);
  return root;
}

void PoseGraphBackend::MovePart(int piece, const Pose2& correction) {
  const std::vector<int> part = PartOfPiece();
  const int moved = part[piece];
  for (size_t k = 0; k < piece_of_node_.size(); ++k) {
    if (part[piece_of_node_[k]] == moved) global_[k] = correction * global_[k];
  }
  global_from_local_ = correction * global_from_local_;
}

void PoseGraphBackend::Optimize(int last_node, int iterations, const Pose2& last_local,
                                MapBuildSummary* summary) {
  optimized_edges_ = edges_.size();
  std::vector<Pose2> poses(global_.begin(), global_.begin() + last_node + 1);
  PoseGraphOptions graph = options_.pose_graph;
  graph.max_iterations = iterations;
  for (int round = 0; round < 3; ++round) {
    std::vector<PoseGraphEdge> used;
    std::vector<size_t> ids;
    for (size_t k = 0; k < edges_.size(); ++k) {
      if (!edge_rejected_[k] && edges_[k].to <= last_node) {
        used.push_back(edges_[k]);
        ids.push_back(k);
      }
    }
    // Each part of the graph is held by the first node of its lowest piece.
    std::vector<int> fixed;
    const std::vector<int> part = PartOfPiece();
    for (int p = 0; p < pieces(); ++p) {
      if (part[p] == p && first_node_of_piece_[p] <= last_node) fixed.push_back(first_node_of_piece_[p]);
    }
    OptimizePoseGraph(&poses, used, graph, fixed);
    ++summary->optimizations;
    int dropped = 0;
    for (size_t u = 0; u < used.size(); ++u) {
      if (used[u].kind != PoseGraphEdge::Kind::kLoop ||
          EdgeError(poses, used[u]) <= options_.loop.reject_sigmas)
        continue;
      edge_rejected_[ids[u]] = true;
      loop_closures_[edge_closure_[ids[u]]].rejected = true;
      ++dropped;
    }
    summary->loops_rejected += dropped;
    if (dropped == 0) break;
  }
  for (int k = 0; k <= last_node; ++k) global_[k] = poses[k];
  global_from_local_ = global_[last_node] * last_local.inverse();
}

}  // namespace twintag::mapping
