#pragma once
// A 2D scanning LiDAR by exact ray casting against the world's segments.

#include <random>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/sim/scene.h"
#include "twintag/sim/world.h"

namespace twintag::sim {

class LidarSimulator {
 public:
  LidarSimulator(const World& world, const LaserSim& laser);

  // Exact range along one ray from `origin` (map frame); +inf if nothing is hit.
  double CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction) const;
  // A noisy scan taken from map_from_base, in the dataset's conventions.
  Scan Simulate(double t, const Pose2& map_from_base, std::mt19937_64& rng) const;

 private:
  LaserSim laser_;
  std::vector<Segment2> segments_;
};

}  // namespace twintag::sim
