// The only file of the localizer that includes Ceres.
#include "twintag/localization/scan_refiner.h"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "twintag/ceres_costs/grid_costs.h"

namespace twintag::localization {
namespace {
// Cell closeness peaks below 1 so the bicubic overshoot between two obstacle
// cells (a wall on a cell edge) stays below 1 too: the residual 1 - c then
// keeps its sign and the optimum is the interpolant's peak, the band's
// middle, not the two places where the overshoot crosses 1.
constexpr double kPeak = 0.8;
// End points within this many closeness widths of a wall carry information.
constexpr double kWallSigmas = 2.0;
}  // namespace

std::string ScanRefinerOptions::Check() const {
  if (!(sigma_m > 0.0)) return "refine sigma must be > 0";
  if (!(max_correction_m > 0.0) || !(max_correction_rad > 0.0)) return "refine max correction must be > 0";
  if (!(translation_weight >= 0.0) || !(rotation_weight >= 0.0)) return "refine prior weights must be >= 0";
  if (min_points < 3) return "refine min_points must be >= 3";
  if (max_iterations < 1) return "refine max_iterations must be >= 1";
  if (!(point_sigma_m > 0.0)) return "refine point sigma must be > 0";
  return "";
}

// 1 - closeness per cell (0 on obstacles), for ceres::BiCubicInterpolator;
// outside the map the cost is 1.
class ClosenessGrid {
 public:
  enum { DATA_DIMENSION = 1 };
  explicit ClosenessGrid(const ScanRefiner& refiner) : refiner_(refiner) {}
  void GetValue(int row, int col, double* value) const {
    const DistanceField& f = *refiner_.field_;
    if (row < 0 || col < 0 || row >= f.height() || col >= f.width()) {
      *value = 1.0;
      return;
    }
    *value = 1.0 - refiner_.closeness_by_code_[f.code(col, row) >> ScanRefiner::kShift];
  }

 private:
  const ScanRefiner& refiner_;
};

ScanRefiner::ScanRefiner(const DistanceField* field, const ScanRefinerOptions& options)
    : field_(field), options_(options) {
  const int entries = (DistanceField::kMaxCode >> kShift) + 1;
  closeness_by_code_.resize(entries);
  for (int i = 0; i < entries; ++i) {
    const double d =
        field->CodeToMetres(static_cast<uint16_t>(std::min<int>(DistanceField::kMaxCode, i << kShift)));
    closeness_by_code_[i] =
        static_cast<float>(kPeak * std::exp(-d * d / (2.0 * options.sigma_m * options.sigma_m)));
  }
}

double ScanRefiner::MeanCloseness(const ScanBeams& beams, const Pose2& map_from_base) const {
  if (beams.end_in_base.empty()) return 0.0;
  const ClosenessGrid grid(*this);
  const ceres::BiCubicInterpolator<ClosenessGrid> interpolator(grid);
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  const double inv = 1.0 / field_->resolution();
  double sum = 0.0;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    const Eigen::Vector2d p = grid_from_base * e.cast<double>();
    double cost = 1.0;
    interpolator.Evaluate(p.y() * inv - 0.5, p.x() * inv - 0.5, &cost);
    sum += 1.0 - cost;
  }
  return sum / beams.end_in_base.size();
}

double ScanRefiner::CellCloseness(const ScanBeams& beams, const Pose2& map_from_base) const {
  if (beams.end_in_base.empty()) return 0.0;
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  double sum = 0.0;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    const Eigen::Vector2d p = grid_from_base * e.cast<double>();
    const uint16_t code = field_->CodeAtGridPoint(p.x(), p.y());
    if (code != DistanceField::kMaxCode) sum += closeness_by_code_[code >> kShift];
  }
  return sum / beams.end_in_base.size();
}

double ScanRefiner::BestAlternativeAlong(const ScanBeams& beams, const Pose2& map_from_base,
                                         const Eigen::Vector3d& direction, double half_range, double step,
                                         double exclusion) const {
  double best = -1.0;
  const int steps = static_cast<int>(std::floor(half_range / step));
  for (int i = -steps; i <= steps; ++i) {
    const double s = i * step;
    if (std::abs(s) <= exclusion) continue;
    const Pose2 candidate(map_from_base.x + s * direction.x(), map_from_base.y + s * direction.y(),
                          NormalizeAngle(map_from_base.yaw + s * direction.z()));
    best = std::max(best, CellCloseness(beams, candidate));
  }
  return best;
}

Eigen::Matrix3d ScanRefiner::Information(const ScanBeams& beams, const Pose2& map_from_base) const {
  const int n = static_cast<int>(beams.end_in_base.size());
  if (n < options_.min_points) return Eigen::Matrix3d::Zero();
  const ClosenessGrid grid(*this);
  const ceres::BiCubicInterpolator<ClosenessGrid> interpolator(grid);
  const Pose2 start = field_->grid_from_map() * map_from_base;
  const double inv = 1.0 / field_->resolution();
  // Only points on a wall inform: one far from every wall (a wall the
  // estimate has not reached yet, the map's edge) sits on a slope whose
  // curvature says nothing about where the pose is.
  const double max_residual = 1.0 - kPeak * std::exp(-0.5 * kWallSigmas * kWallSigmas);
  std::vector<char> on_wall(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = start * beams.end_in_base[i].cast<double>();
    double residual = 1.0;
    interpolator.Evaluate(p.y() * inv - 0.5, p.x() * inv - 0.5, &residual);
    on_wall[i] = residual <= max_residual;
  }
  // The gradient J^T r of 1/2 sum r^2 (r = 1 - closeness, the grid's value);
  // its central differences give the full Hessian (J^T J alone vanishes at
  // the closeness peak).
  const auto gradient = [&](const double* pose) {
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!on_wall[i]) continue;
      const double ex = beams.end_in_base[i].x(), ey = beams.end_in_base[i].y();
      const double x = c * ex - s * ey + pose[0], y = s * ex + c * ey + pose[1];
      double r = 0.0, dr_drow = 0.0, dr_dcol = 0.0;
      interpolator.Evaluate(y * inv - 0.5, x * inv - 0.5, &r, &dr_drow, &dr_dcol);
      const double dr_dx = dr_dcol * inv, dr_dy = dr_drow * inv;
      g += r * Eigen::Vector3d(dr_dx, dr_dy, dr_dx * (-s * ex - c * ey) + dr_dy * (c * ex - s * ey));
    }
    return g;
  };
  const double steps[3] = {0.2 * field_->resolution(), 0.2 * field_->resolution(), 0.004};
  Eigen::Matrix3d hessian;
  for (int k = 0; k < 3; ++k) {
    double plus[3] = {start.x, start.y, start.yaw}, minus[3] = {start.x, start.y, start.yaw};
    plus[k] += steps[k];
    minus[k] -= steps[k];
    hessian.col(k) = (gradient(plus) - gradient(minus)) / (2.0 * steps[k]);
  }
  hessian = 0.5 * (hessian + hessian.transpose()).eval();
  // A point on its wall curves the cost by kPeak (1 - kPeak) / sigma^2 per
  // metre^2 across the wall; a measurement with point_sigma has 1 / point_sigma^2.
  const double to_information = options_.sigma_m * options_.sigma_m /
                                (kPeak * (1.0 - kPeak) * options_.point_sigma_m * options_.point_sigma_m);
  // Off the optimum the Hessian can be indefinite: no information there.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(hessian);
  const Eigen::Vector3d clamped = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix3d in_grid =
      to_information * eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  // (x, y) in the grid = R (x, y) in the map + t.
  const double c = std::cos(field_->grid_from_map().yaw), s = std::sin(field_->grid_from_map().yaw);
  Eigen::Matrix3d grid_from_map_jacobian;
  grid_from_map_jacobian << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return grid_from_map_jacobian.transpose() * in_grid * grid_from_map_jacobian;
}

RefineSummary ScanRefiner::Refine(const ScanBeams& beams, const Pose2& initial) const {
  RefineSummary summary;
  summary.map_from_base = initial;
  if (static_cast<int>(beams.end_in_base.size()) < options_.min_points) return summary;
  summary.closeness_before = MeanCloseness(beams, initial);
  const ClosenessGrid grid(*this);
  const ceres::BiCubicInterpolator<ClosenessGrid> interpolator(grid);
  const Pose2 start = field_->grid_from_map() * initial;
  double pose[3] = {start.x, start.y, start.yaw};
  ceres::Problem problem;
  const double n = static_cast<double>(beams.end_in_base.size());
  // Residual per end point: 1 - closeness where grid_from_base puts it.
  problem.AddResidualBlock(ceres_costs::GridPointsCost<ClosenessGrid>::Create(
                               interpolator, field_->resolution(), beams.end_in_base, 1.0),
                           nullptr, pose);
  // Prior weights are per point so their pull does not fade with more beams.
  problem.AddResidualBlock(ceres_costs::PosePriorCost::Create(start.x, start.y, start.yaw,
                                                              options_.translation_weight * std::sqrt(n),
                                                              options_.rotation_weight * std::sqrt(n)),
                           nullptr, pose);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options_.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  // 1 - closeness is quartic in the distance near the optimum: the default
  // tolerances stop while a few centimetres remain.
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver, &problem, &ceres_summary);
  const Pose2 refined = field_->grid_from_map().inverse() * Pose2(pose[0], pose[1], NormalizeAngle(pose[2]));
  const Pose2 correction = initial.inverse() * refined;
  if (std::hypot(correction.x, correction.y) > options_.max_correction_m ||
      std::abs(correction.yaw) > options_.max_correction_rad) {
    summary.status = RefineStatus::kTooFar;
    return summary;
  }
  summary.closeness_after = MeanCloseness(beams, refined);
  if (!(summary.closeness_after >= summary.closeness_before)) {
    summary.status = RefineStatus::kNoImprovement;
    summary.information = Information(beams, initial);
    return summary;
  }
  summary.status = RefineStatus::kOk;
  summary.map_from_base = refined;
  summary.information = Information(beams, refined);
  return summary;
}

}  // namespace twintag::localization
