#include "twintag/mapping/ray_contradiction.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "ray_walk.h"

namespace twintag::mapping {

std::string RayContradictionOptions::Check() const {
  if (!(wall_probability > 0.5 && wall_probability <= 1.0)) return "wall_probability must be in (0.5, 1]";
  if (!(free_probability >= 0.0 && free_probability < 0.5)) return "free_probability must be in [0, 0.5)";
  if (!(wall_margin_m >= 0.0)) return "wall_margin must be >= 0";
  return "";
}

double FractionContradicted(const ProbabilityGrid& grid, const FilteredScan& scan,
                            const Eigen::Vector2f& laser_in_base, const Pose2& grid_from_base,
                            const RayContradictionOptions& options) {
  if (scan.hits_in_base.empty()) return 0.0;
  const Eigen::Vector2i from = grid.CellOf((grid_from_base * laser_in_base.cast<double>()).cast<float>());
  const int margin = static_cast<int>(std::ceil(options.wall_margin_m / grid.resolution()));
  int contradicted = 0;
  for (const Eigen::Vector2f& hit : scan.hits_in_base) {
    const Eigen::Vector2i to = grid.CellOf((grid_from_base * hit.cast<double>()).cast<float>());
    if (grid.IsKnown(to) && grid.Probability(to) < options.free_probability) {
      ++contradicted;
      continue;
    }
    const int last = std::max(std::abs(to.x() - from.x()), std::abs(to.y() - from.y())) - margin;
    int step = 0;
    const bool clear =
        internal::WalkRay(from, to, internal::Connectivity::kEight, [&](const Eigen::Vector2i& cell) {
          return step++ >= last || grid.Probability(cell) < options.wall_probability;
        });
    contradicted += !clear;
  }
  return static_cast<double>(contradicted) / scan.hits_in_base.size();
}

}  // namespace twintag::mapping
