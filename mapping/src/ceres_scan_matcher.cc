// Ceres refinement of a scan pose on the interpolated probability grid. The
// only place the scan matcher includes Ceres.

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <cmath>

#include "twintag/mapping/scan_matching.h"

namespace twintag::mapping {

namespace {

// 1 - P(occupied) on the lattice, for ceres::BiCubicInterpolator.
class CostGrid {
 public:
  enum { DATA_DIMENSION = 1 };
  explicit CostGrid(const ProbabilityGrid& grid) : grid_(grid) {}
  void GetValue(int row, int column, double* value) const {
    *value = 1.0 - grid_.Probability(Eigen::Vector2i(column, row));
  }

 private:
  const ProbabilityGrid& grid_;
};

// Residual per point: weight * (1 - P) at the point placed by the pose.
// Parameter block: map_from_base as (x, y, yaw).
class OccupiedSpaceCost {
 public:
  OccupiedSpaceCost(const ceres::BiCubicInterpolator<CostGrid>& interpolator, double resolution,
                    const std::vector<Eigen::Vector2f>& points, double weight)
      : interpolator_(interpolator), inv_resolution_(1.0 / resolution), points_(points), weight_(weight) {}

  template <typename T>
  bool operator()(const T* const pose, T* residuals) const {
    const T c = ceres::cos(pose[2]), s = ceres::sin(pose[2]);
    for (size_t i = 0; i < points_.size(); ++i) {
      const T px(static_cast<double>(points_[i].x())), py(static_cast<double>(points_[i].y()));
      const T x = c * px - s * py + pose[0];
      const T y = s * px + c * py + pose[1];
      // Cell (i, j) has its centre at ((i + 0.5) r, (j + 0.5) r).
      interpolator_.Evaluate(y * inv_resolution_ - 0.5, x * inv_resolution_ - 0.5, &residuals[i]);
      residuals[i] *= T(weight_);
    }
    return true;
  }

  static ceres::CostFunction* Create(const ceres::BiCubicInterpolator<CostGrid>& interpolator,
                                     double resolution, const std::vector<Eigen::Vector2f>& points,
                                     double weight) {
    return new ceres::AutoDiffCostFunction<OccupiedSpaceCost, ceres::DYNAMIC, 3>(
        new OccupiedSpaceCost(interpolator, resolution, points, weight), static_cast<int>(points.size()));
  }

 private:
  const ceres::BiCubicInterpolator<CostGrid>& interpolator_;
  double inv_resolution_;
  const std::vector<Eigen::Vector2f>& points_;
  double weight_;
};

// Soft prior: weighted difference to the prior pose.
struct PriorCost {
  template <typename T>
  bool operator()(const T* const pose, T* residuals) const {
    residuals[0] = T(translation_weight) * (pose[0] - T(prior.x));
    residuals[1] = T(translation_weight) * (pose[1] - T(prior.y));
    // Wrapped difference; the yaw stays within a small window of the prior.
    T d = pose[2] - T(prior.yaw);
    while (d > T(M_PI)) d -= T(2.0 * M_PI);
    while (d < T(-M_PI)) d += T(2.0 * M_PI);
    residuals[2] = T(rotation_weight) * d;
    return true;
  }
  static ceres::CostFunction* Create(const Pose2& prior, double translation_weight, double rotation_weight) {
    return new ceres::AutoDiffCostFunction<PriorCost, 3, 3>(
        new PriorCost{prior, translation_weight, rotation_weight});
  }
  Pose2 prior;
  double translation_weight;
  double rotation_weight;
};

}  // namespace

std::string CeresMatcherOptions::Check() const {
  if (!(occupied_weight > 0.0)) return "occupied_weight must be > 0";
  if (!(translation_weight >= 0.0) || !(rotation_weight >= 0.0)) return "prior weights must be >= 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  return "";
}

MatchResult RefineMatch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2f>& hits_in_base,
                        const Pose2& initial, const Pose2& prior, const CeresMatcherOptions& options) {
  MatchResult result;
  result.map_from_base = initial;
  if (hits_in_base.empty()) {
    result.status = MatchStatus::kTooFewPoints;
    return result;
  }
  const CostGrid cost_grid(grid);
  const ceres::BiCubicInterpolator<CostGrid> interpolator(cost_grid);
  double pose[3] = {initial.x, initial.y, initial.yaw};
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(
      OccupiedSpaceCost::Create(interpolator, grid.resolution(), hits_in_base,
                                options.occupied_weight / std::sqrt(hits_in_base.size())),
      nullptr, pose);
  problem.AddResidualBlock(PriorCost::Create(prior, options.translation_weight, options.rotation_weight),
                           nullptr, pose);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  result.map_from_base = Pose2(pose[0], pose[1], NormalizeAngle(pose[2]));
  result.score = ScoreMatch(grid, hits_in_base, result.map_from_base);
  result.status = summary.IsSolutionUsable() ? MatchStatus::kOk : MatchStatus::kLowScore;
  result.message = summary.BriefReport();
  return result;
}

}  // namespace twintag::mapping
