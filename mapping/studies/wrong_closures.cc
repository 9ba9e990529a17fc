#include "wrong_closures.h"

#include <algorithm>
#include <cmath>

#include "twintag/common/angles.h"

namespace twintag::bench {

WrongClosures::WrongClosures(const WrongClosureOptions& options, const mapping::MapBuilderOptions& builder)
    : WrongClosures([&] {
        WrongClosureOptions o = options;
        o.min_node_gap = builder.loop.min_node_gap;
        o.sigma_translation_m = builder.loop.sigma_translation_m;
        o.sigma_rotation_rad = builder.loop.sigma_rotation_rad;
        return o;
      }()) {}

std::vector<mapping::PoseGraphEdge> WrongClosures::At(int node, int nodes, const std::vector<Pose2>& global) {
  if (!chosen_) {
    chosen_ = true;
    if (options_.count > 0 && nodes > options_.min_node_gap + 1) {
      std::uniform_int_distribution<int> pick(options_.min_node_gap, nodes - 1);
      for (int k = 0; k < options_.count; ++k) at_.push_back(pick(rng_));
      std::sort(at_.begin(), at_.end());
    }
  }
  std::vector<mapping::PoseGraphEdge> edges;
  while (next_ < at_.size() && at_[next_] == node) {
    ++next_;
    std::uniform_int_distribution<int> older(0, node - options_.min_node_gap);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const int j = older(rng_);
    const double direction = kPi * unit(rng_);
    mapping::PoseGraphEdge edge;
    edge.kind = mapping::PoseGraphEdge::Kind::kLoop;
    edge.from = j;
    edge.to = node;
    edge.from_T_to = global[j].inverse() * global[node] *
                     Pose2(options_.offset_m * std::cos(direction), options_.offset_m * std::sin(direction),
                           0.3 * unit(rng_));
    edge.sigma_translation_m = options_.sigma_translation_m;
    edge.sigma_rotation_rad = options_.sigma_rotation_rad;
    edges.push_back(edge);
  }
  return edges;
}

}  // namespace twintag::bench
