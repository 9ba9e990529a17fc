#pragma once
// Robustness studies of the map builder: confident wrong loop closures
// offered as if the matcher had found them, each between a node and an older
// one, off by offset_m in a random direction and up to +-0.3 rad. Used by
// bench/wrong-closures and tests/mapping/map_builder_test.cc; the map builder
// only sees a ConstraintInjector (its private seam, mapping/src).

#include <cstdint>
#include <random>
#include <vector>

#include "constraint_injector.h"

namespace twintag::bench {

struct WrongClosureOptions {
  int count = 0;
  double offset_m = 1.0;
  uint64_t seed = 1;
  int min_node_gap = 100;             // As the map builder's loop.min_node_gap.
  double sigma_translation_m = 0.05;  // Claimed as confident as a real closure.
  double sigma_rotation_rad = 0.01;
};

class WrongClosures : public mapping::ConstraintInjector {
 public:
  explicit WrongClosures(const WrongClosureOptions& options) : options_(options), rng_(options.seed) {}
  // With the map builder's gap and loop sigmas.
  WrongClosures(const WrongClosureOptions& options, const mapping::MapBuilderOptions& builder);

  std::vector<mapping::PoseGraphEdge> At(int node, int nodes, const std::vector<Pose2>& global) override;

 private:
  WrongClosureOptions options_;
  std::mt19937_64 rng_;
  bool chosen_ = false;
  std::vector<int> at_;  // The nodes that get one, sorted; chosen up front.
  size_t next_ = 0;
};

}  // namespace twintag::bench
