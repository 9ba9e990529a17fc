#include <algorithm>
#include <cmath>

#include "twintag/common/angles.h"
#include "twintag/mapping/scan_matching.h"

namespace twintag::mapping {

std::string CorrelativeMatcherOptions::Check() const {
  if (!(linear_window_m >= 0.0)) return "linear_window must be >= 0";
  if (!(angular_window_rad >= 0.0 && angular_window_rad <= kPi)) return "angular_window must be in [0, pi]";
  if (!(angular_step_rad >= 0.0)) return "angular_step must be >= 0";
  if (!(translation_prior_sigma_m > 0.0) || !(rotation_prior_sigma_rad > 0.0))
    return "prior sigmas must be > 0";
  if (!(min_score >= 0.0 && min_score <= 1.0)) return "min_score must be in [0, 1]";
  if (min_points < 1) return "min_points must be >= 1";
  return "";
}

double ScoreMatch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                  const Pose2& map_from_base) {
  if (hits_in_base.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : hits_in_base) {
    const Eigen::Vector2d q = map_from_base * p.cast<double>();
    sum += grid.Probability(grid.CellOf(q.cast<float>()));
  }
  return sum / hits_in_base.size();
}

MatchResult MatchCorrelative(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                             const Pose2& initial, const CorrelativeMatcherOptions& options) {
  MatchResult result;
  result.map_from_base = initial;
  if (static_cast<int>(hits_in_base.size()) < options.min_points) {
    result.status = MatchStatus::kTooFewPoints;
    result.message = std::to_string(hits_in_base.size()) + " points";
    return result;
  }
  const double resolution = grid.resolution();
  double max_range = 0.0;
  for (const auto& p : hits_in_base) max_range = std::max(max_range, static_cast<double>(p.norm()));
  // Far returns are few; stepping for them would multiply the angles for little.
  max_range = std::min(max_range, 10.0);
  // One cell of arc at the farthest point (Olson's rule).
  double angular_step = options.angular_step_rad;
  if (angular_step <= 0.0) {
    angular_step =
        std::acos(std::clamp(1.0 - resolution * resolution / (2.0 * max_range * max_range), -1.0, 1.0));
    angular_step = std::max(angular_step, 1e-3);
  }
  const int angular_steps = static_cast<int>(std::ceil(options.angular_window_rad / angular_step));
  const int linear_steps = static_cast<int>(std::ceil(options.linear_window_m / resolution));

  const double inv_sigma_t2 =
      1.0 / (2.0 * options.translation_prior_sigma_m * options.translation_prior_sigma_m);
  const double inv_sigma_r2 =
      1.0 / (2.0 * options.rotation_prior_sigma_rad * options.rotation_prior_sigma_rad);
  double best = -1.0;
  Pose2 best_pose = initial;
  double best_raw = 0.0;
  std::vector<Eigen::Vector2i> cells(hits_in_base.size());
  for (int a = -angular_steps; a <= angular_steps; ++a) {
    const double dyaw = a * angular_step;
    const Pose2 rotated(initial.x, initial.y, initial.yaw + dyaw);
    for (size_t i = 0; i < hits_in_base.size(); ++i) {
      cells[i] = grid.CellOf((rotated * hits_in_base[i].cast<double>()).cast<float>());
    }
    for (int iy = -linear_steps; iy <= linear_steps; ++iy) {
      for (int ix = -linear_steps; ix <= linear_steps; ++ix) {
        const Eigen::Vector2i shift(ix, iy);
        double sum = 0.0;
        for (const auto& c : cells) sum += grid.Probability(c + shift);
        const double raw = sum / cells.size();
        const double dx = ix * resolution, dy = iy * resolution;
        const double score = raw * std::exp(-(dx * dx + dy * dy) * inv_sigma_t2 - dyaw * dyaw * inv_sigma_r2);
        if (score > best) {
          best = score;
          best_raw = raw;
          best_pose = Pose2(initial.x + dx, initial.y + dy, NormalizeAngle(initial.yaw + dyaw));
        }
      }
    }
  }
  result.map_from_base = best_pose;
  result.score = best_raw;
  if (best_raw < options.min_score) {
    result.status = MatchStatus::kLowScore;
    result.map_from_base = initial;
    result.message = "best score " + std::to_string(best_raw);
    return result;
  }
  result.status = MatchStatus::kOk;
  return result;
}

}  // namespace twintag::mapping
