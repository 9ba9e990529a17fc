#include "pose_graph_backend.h"

#include <cmath>

namespace twintag::mapping {

void PoseGraphBackend::AddNode(int node, const Pose2& local_from_base) {
  global_[node] = global_from_local_ * local_from_base;
}

void PoseGraphBackend::AddSequentialEdge(int node, const Pose2& previous_local, const Pose2& local,
                                         bool matched) {
  PoseGraphEdge edge;
  edge.from = node - 1;
  edge.to = node;
  edge.from_T_to = previous_local.inverse() * local;
  const double d = std::hypot(edge.from_T_to.x, edge.from_T_to.y);
  edge.sigma_translation_m =
      options_.sequential_sigma_translation_m + options_.sequential_sigma_translation_per_m * d;
  edge.sigma_rotation_rad = options_.sequential_sigma_rotation_rad +
                            options_.sequential_sigma_rotation_per_rad * std::abs(edge.from_T_to.yaw);
  if (!matched) {
    edge.sigma_translation_m *= 3.0;
    edge.sigma_rotation_rad *= 3.0;
  }
  edges_.push_back(edge);
  edge_rejected_.push_back(false);
  edge_closure_.push_back(-1);
}

void PoseGraphBackend::AddLoopClosure(const PoseGraphEdge& edge, const LoopClosure& closure) {
  edges_.push_back(edge);
  edge_rejected_.push_back(false);
  edge_closure_.push_back(static_cast<int>(loop_closures_.size()));
  loop_closures_.push_back(closure);
}

void PoseGraphBackend::Optimize(int last_node, int iterations, const Pose2& last_local,
                                MapBuildSummary* summary) {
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
    OptimizePoseGraph(&poses, used, graph);
    ++summary->optimizations;
    int dropped = 0;
    for (size_t u = 0; u < used.size(); ++u) {
      if (used[u].kind != PoseGraphEdge::Kind::kLoop ||
          EdgeError(poses, used[u]) <= options_.loop_reject_sigmas)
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
