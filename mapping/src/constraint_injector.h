#pragma once
// The map builder's one seam for robustness studies (mapping/studies):
// loop closures from outside the matcher, offered at every node after its
// loop search and treated like found ones. The public BuildMap never injects.

#include <functional>
#include <vector>

#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

class ConstraintInjector {
 public:
  virtual ~ConstraintInjector() = default;
  // global: the current estimate of nodes 0..node (of `nodes` in all).
  virtual std::vector<PoseGraphEdge> At(int node, int nodes, const std::vector<Pose2>& global) = 0;
};

// BuildMap with closures offered by `injector` (may be null).
MapBuildResult BuildMapInjecting(const Dataset& dataset, const MapBuilderOptions& options,
                                 const std::function<void(long done, long total)>& progress,
                                 ConstraintInjector* injector);

}  // namespace twintag::mapping
