#include "twintag/mapping/pose_graph.h"

#include <ceres/ceres.h>

#include <cmath>

namespace twintag::mapping {

namespace {

template <typename T>
T WrapAngle(T a) {
  // atan2(sin, cos) is smooth for autodiff and wraps to (-pi, pi].
  return ceres::atan2(ceres::sin(a), ceres::cos(a));
}

// Blocks: pose_a[3], pose_b[3] as (x, y, yaw) in the map frame.
// Residual: (a^-1 * b) (-) measured, divided by the sigmas.
class RelativePoseError {
 public:
  explicit RelativePoseError(const PoseGraphEdge& edge)
      : measured_(edge.from_T_to),
        inv_sigma_t_(1.0 / edge.sigma_translation_m),
        inv_sigma_weak_t_(1.0 / (edge.sigma_weak_translation_m > 0.0 ? edge.sigma_weak_translation_m
                                                                     : edge.sigma_translation_m)),
        weak_axis_yaw_(edge.sigma_weak_translation_m > 0.0 ? edge.weak_axis_yaw : 0.0),
        inv_sigma_r_(1.0 / edge.sigma_rotation_rad) {}

  template <typename T>
  bool operator()(const T* const a, const T* const b, T* residual) const {
    const T c = ceres::cos(a[2]), s = ceres::sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    // b in a's frame.
    const T rel_x = c * dx + s * dy;
    const T rel_y = -s * dx + c * dy;
    // Error expressed along the weak axis and across it, in the measured
    // `to` frame (with no weak axis: that frame's x and y).
    const double axis = measured_.yaw + weak_axis_yaw_;
    const T mc = T(std::cos(axis)), ms = T(std::sin(axis));
    const T ex = rel_x - T(measured_.x), ey = rel_y - T(measured_.y);
    residual[0] = (mc * ex + ms * ey) * T(inv_sigma_weak_t_);
    residual[1] = (-ms * ex + mc * ey) * T(inv_sigma_t_);
    residual[2] = WrapAngle(b[2] - a[2] - T(measured_.yaw)) * T(inv_sigma_r_);
    return true;
  }

  static ceres::CostFunction* Create(const PoseGraphEdge& edge) {
    return new ceres::AutoDiffCostFunction<RelativePoseError, 3, 3, 3>(new RelativePoseError(edge));
  }

 private:
  Pose2 measured_;
  double inv_sigma_t_, inv_sigma_weak_t_, weak_axis_yaw_, inv_sigma_r_;
};

}  // namespace

std::string PoseGraphOptions::Check() const {
  if (!(loop_loss_scale > 0.0)) return "loop_loss_scale must be > 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (threads < 1) return "threads must be >= 1";
  return "";
}

double EdgeError(const std::vector<Pose2>& poses, const PoseGraphEdge& edge) {
  // The residual the solver sees, so both whiten the same way.
  const Pose2& from = poses[edge.from];
  const Pose2& to = poses[edge.to];
  const double a[3] = {from.x, from.y, from.yaw}, b[3] = {to.x, to.y, to.yaw};
  double residual[3];
  const RelativePoseError whitened(edge);
  whitened(a, b, residual);
  return std::sqrt(residual[0] * residual[0] + residual[1] * residual[1] + residual[2] * residual[2]);
}

PoseGraphSummary OptimizePoseGraph(std::vector<Pose2>* poses, const std::vector<PoseGraphEdge>& edges,
                                   const PoseGraphOptions& options, const std::vector<int>& fixed_nodes) {
  PoseGraphSummary out;
  if (poses->size() < 2) {
    out.status = SolveStatus::kConverged;
    return out;
  }
  std::vector<double> parameters(3 * poses->size());
  for (size_t i = 0; i < poses->size(); ++i) {
    parameters[3 * i] = (*poses)[i].x;
    parameters[3 * i + 1] = (*poses)[i].y;
    parameters[3 * i + 2] = (*poses)[i].yaw;
  }
  ceres::Problem problem;
  for (const PoseGraphEdge& edge : edges) {
    ceres::LossFunction* loss =
        edge.kind == PoseGraphEdge::Kind::kLoop ? new ceres::CauchyLoss(options.loop_loss_scale) : nullptr;
    problem.AddResidualBlock(RelativePoseError::Create(edge), loss, &parameters[3 * edge.from],
                             &parameters[3 * edge.to]);
  }
  for (int node : fixed_nodes) {
    // A node no edge touches is not in the problem and keeps its pose anyway.
    if (problem.HasParameterBlock(&parameters[3 * node]))
      problem.SetParameterBlockConstant(&parameters[3 * node]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = options.threads;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.seconds = summary.total_time_in_seconds;
  out.message = summary.BriefReport();
  if (!summary.IsSolutionUsable()) {
    out.status = SolveStatus::kFailed;
    return out;
  }
  out.status =
      summary.termination_type == ceres::CONVERGENCE ? SolveStatus::kConverged : SolveStatus::kNoConvergence;
  for (size_t i = 0; i < poses->size(); ++i) {
    (*poses)[i] = Pose2(parameters[3 * i], parameters[3 * i + 1], NormalizeAngle(parameters[3 * i + 2]));
  }
  return out;
}

}  // namespace twintag::mapping
