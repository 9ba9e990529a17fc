// Ceres refinement of a scan pose on the interpolated probability grid. The
// only place the scan matcher includes Ceres.

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "grid_costs.h"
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

}  // namespace

std::string CeresMatcherOptions::Check() const {
  if (!(occupied_weight > 0.0)) return "occupied_weight must be > 0";
  if (!(translation_weight >= 0.0) || !(rotation_weight >= 0.0)) return "prior weights must be >= 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(hold_degenerate_ratio >= 0.0 && hold_degenerate_ratio < 1.0))
    return "hold_degenerate_ratio must be in [0, 1)";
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
  // The grid's frame is the map's: the pose is map_from_base.
  const ceres::ResidualBlockId grid_block = problem.AddResidualBlock(
      GridPointsCost<CostGrid>::Create(interpolator, grid.resolution(), hits_in_base,
                                       options.occupied_weight / std::sqrt(hits_in_base.size())),
      nullptr, pose);
  problem.AddResidualBlock(
      PosePriorCost::Create(prior.x, prior.y, prior.yaw, options.translation_weight, options.rotation_weight),
      nullptr, pose);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (summary.IsSolutionUsable()) {
    // The grid's information on the translation at the solution: for the
    // hold, and for the weak axis a loop closure's sigma follows.
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.residual_blocks = {grid_block};
    ceres::CRSMatrix jacobian;
    if (problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &jacobian)) {
      Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
      for (int row = 0; row < jacobian.num_rows; ++row) {
        Eigen::Vector2d j = Eigen::Vector2d::Zero();
        for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
          if (jacobian.cols[k] < 2) j[jacobian.cols[k]] = jacobian.values[k];
        }
        information += j * j.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(information);
      result.information_ratio =
          eigen.eigenvalues()[1] > 0.0 ? eigen.eigenvalues()[0] / eigen.eigenvalues()[1] : 0.0;
      const Eigen::Vector2d axis = eigen.eigenvectors().col(0);
      result.weak_axis_yaw = std::atan2(axis.y(), axis.x());
      if (result.information_ratio < options.hold_degenerate_ratio) {
        const Eigen::Vector2d offset(prior.x - pose[0], prior.y - pose[1]);
        pose[0] += axis.x() * axis.dot(offset);
        pose[1] += axis.y() * axis.dot(offset);
        result.held_degenerate = true;
      }
    }
  }
  result.map_from_base = Pose2(pose[0], pose[1], NormalizeAngle(pose[2]));
  result.score = ScoreMatch(grid, hits_in_base, result.map_from_base);
  result.status = summary.IsSolutionUsable() ? MatchStatus::kOk : MatchStatus::kLowScore;
  result.message = summary.BriefReport();
  return result;
}

}  // namespace twintag::mapping
