#pragma once
// Branch-and-bound correlative matching of a scan against a finished submap
// over a large window (Hess et al. 2016, "Real-time loop closure in 2D
// LIDAR SLAM"): precomputed max-pooled grids give upper bounds for whole
// blocks of translations, so most of the window is never scored.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "twintag/common/pose2.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/scan_matching.h"

namespace twintag::mapping {

struct FastMatcherOptions {
  int branch_and_bound_depth = 7;    // Coarsest block: 2^(depth-1) cells.
  double linear_window_m = 7.0;      // +-this around the initial guess.
  double angular_window_rad = 0.52;  // +-30 deg.
  double min_score = 0.55;           // Mean probability at the points.
  int min_points = 20;

  std::string Check() const;
};

// The best match, and the best one at least a separation away from it (in
// translation or in rotation): two close scores mean the scan fits two
// places of the grid equally well.
struct RunnerUpMatch {
  MatchResult best;
  bool has_runner_up = false;
  Pose2 runner_up_grid_from_base;
  double runner_up_score = 0.0;  // 0 when no other place reached the minimum score.
};

class FastCorrelativeMatcher {
 public:
  FastCorrelativeMatcher(const ProbabilityGrid& grid, int depth);

  MatchResult Match(const std::vector<Eigen::Vector2f>& hits_in_base, const Pose2& initial_grid_from_base,
                    const FastMatcherOptions& options) const;
  // Match, then the best leaf farther than separation_m in translation or
  // separation_rad in rotation from the best one; only a runner-up scoring at
  // least runner_up_min_ratio of the best is looked for (the search prunes
  // the rest).
  RunnerUpMatch MatchWithRunnerUp(const std::vector<Eigen::Vector2f>& hits_in_base,
                                  const Pose2& initial_grid_from_base, const FastMatcherOptions& options,
                                  double separation_m, double separation_rad,
                                  double runner_up_min_ratio = 0.0) const;
  size_t MemoryBytes() const;

 private:
  friend class BranchAndBoundSearch;  // The search over the levels (fast_correlative_matcher.cc).

  struct Level {
    int width = 0, height = 0;
    uint8_t outside = 0;                   // Beyond the stored block: the grid's unknown value.
    std::vector<uint8_t> max_probability;  // 0..255
    uint8_t at(int x, int y) const {
      return (x < 0 || y < 0 || x >= width || y >= height)
                 ? outside
                 : max_probability[static_cast<size_t>(y) * width + x];
    }
  };
  double resolution_;
  Eigen::Vector2i origin_;     // Lattice cell of level storage (0, 0).
  std::vector<Level> levels_;  // levels_[d]: max over the 2^d x 2^d block starting at each cell.
};

}  // namespace twintag::mapping
