#pragma once
// Scan-to-grid matching for the SLAM front end: an exhaustive correlative
// search over a small window around the prior (Olson 2009), refined by a
// Ceres least-squares fit on the bicubically interpolated grid (as in
// Cartographer's real-time matcher). The Ceres functor lives in the .cc.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "twintag/common/enum_names.h"
#include "twintag/common/pose2.h"
#include "twintag/mapping/probability_grid.h"

namespace twintag::mapping {

enum class MatchStatus {
  kOk,
  kTooFewPoints,  // Nothing to match: keep the prior.
  kLowScore,      // The best candidate explains too few points.
};
inline constexpr EnumName<MatchStatus> kMatchStatusNames[] = {
    {MatchStatus::kOk, "ok"},
    {MatchStatus::kTooFewPoints, "too few points"},
    {MatchStatus::kLowScore, "low score"},
};
inline const char* MatchStatusName(MatchStatus status) { return NameOf(kMatchStatusNames, status); }

struct MatchResult {
  MatchStatus status = MatchStatus::kTooFewPoints;
  Pose2 map_from_base;
  double score = 0.0;  // Mean grid probability at the matched points, in [0, 1].
  // RefineMatch: the least over the most constrained translation
  // direction's information, and whether the least was held at the prior
  // (hold_degenerate_ratio).
  double information_ratio = 1.0;
  double weak_axis_yaw = 0.0;  // The least constrained translation direction, in the grid's frame.
  bool held_degenerate = false;
  std::string message;
};

struct CorrelativeMatcherOptions {
  double linear_window_m = 0.15;  // Search +-this in x and y around the prior.
  double angular_window_rad = 0.2;
  double angular_step_rad = 0.0;  // 0: derived from the scan's extent (one cell at the farthest point).
  // Candidates are scored by mean probability times a Gaussian prior on the
  // distance to the initial pose, so flat or repetitive areas stay near it.
  double translation_prior_sigma_m = 0.3;
  double rotation_prior_sigma_rad = 0.5;
  double min_score = 0.35;
  int min_points = 10;

  std::string Check() const;
};

MatchResult MatchCorrelative(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                             const Pose2& initial_map_from_base, const CorrelativeMatcherOptions& options);

struct CeresMatcherOptions {
  double occupied_weight = 1.0;
  // Weak: the grid decides; the prior only holds directions the grid leaves
  // free (a corridor's axis).
  double translation_weight = 1.0;  // Pull toward the prior, per metre.
  double rotation_weight = 4.0;     // Pull toward the prior, per radian.
  int max_iterations = 20;
  // A translation direction the scan barely constrains (the grid's
  // information along it below this fraction of the best-constrained one: a
  // corridor's axis) keeps the prior's value: the fit would slide along it on
  // noise. 0: off. The simulated 60 m corridor: ATE 1.19 -> 0.10 m, occupied
  // precision 0.95 -> 0.998 (docs/mapping.md).
  double hold_degenerate_ratio = 0.05;

  std::string Check() const;
};

// Refines `initial` (usually the correlative result), softly held near `prior`.
MatchResult RefineMatch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                        const Pose2& initial_map_from_base, const Pose2& prior_map_from_base,
                        const CeresMatcherOptions& options);

// Mean probability of the grid at the scan's points placed at map_from_base.
double ScoreMatch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                  const Pose2& map_from_base);

}  // namespace twintag::mapping
