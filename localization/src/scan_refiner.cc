#include "twintag/localization/scan_refiner.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace twintag::localization {
namespace {
// Cell closeness peaks below 1 so the bicubic overshoot between two obstacle
// cells (a wall on a cell edge) stays below 1 too: the residual 1 - c then
// keeps its sign and the optimum is the interpolant's peak, the band's
// middle, not the two places where the overshoot crosses 1.
constexpr double kPeak = 0.8;
// End points within this many closeness widths of a wall carry information.
constexpr double kWallSigmas = 2.0;
// Newton's method: curvature below this fraction of one wall point's is
// treated as this much (a corridor's length); a step moves at most one
// closeness width (yaw: at a 1 m lever arm); it has converged below 10 um /
// 1 urad; it gives up after this many rejected steps in a row.
constexpr double kCurvatureFloor = 1e-3;
constexpr double kConvergedM = 1e-5;
constexpr double kConvergedRad = 1e-6;
// An undamped step on a positive definite Hessian this small is taken
// without another pass: Newton's next one would be ~1e-8.
constexpr double kFinalStepM = 1e-4;
constexpr double kFinalStepRad = 1e-5;
constexpr int kMaxRejections = 6;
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

struct ScanRefiner::Evaluation {
  double cost = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  // The Hessian of the points on a wall only: only they inform. One far
  // from every wall (a wall the estimate has not reached yet, the map's
  // edge) sits on a slope whose curvature says nothing about the pose.
  Eigen::Matrix3d wall_hessian = Eigen::Matrix3d::Zero();
  double mean_closeness = 0.0;
};

ScanRefiner::ScanRefiner(const DistanceField* field, const ScanRefinerOptions& options)
    : field_(field), options_(options), surface_(field, options.sigma_m, kPeak) {}

ScanRefiner::Evaluation ScanRefiner::Evaluate(const ScanBeams& beams, const Eigen::Vector3d& pose,
                                              const Eigen::Vector3d& prior) const {
  Evaluation e;
  const double max_residual = 1.0 - kPeak * std::exp(-0.5 * kWallSigmas * kWallSigmas);
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  double residual_sum = 0.0;
  for (const Eigen::Vector2f& point : beams.end_in_base) {
    const double ex = point.x(), ey = point.y();
    // The point's offset from the base, rotated, and its derivative in yaw.
    const double rx = c * ex - s * ey, ry = s * ex + c * ey;
    const SurfaceSample f = surface_.Sample(rx + pose.x(), ry + pose.y());
    const double r = f.value;
    residual_sum += r;
    // dr/d(x, y, yaw); the point moves by (-ry, rx) per radian.
    const Eigen::Vector3d jacobian(f.gradient.x(), f.gradient.y(),
                                   -ry * f.gradient.x() + rx * f.gradient.y());
    // d2r: the surface's Hessian through dp/dpose = [I | (-ry, rx)], and the
    // point's second derivative in yaw, -(rx, ry).
    const Eigen::Vector2d lever(-ry, rx);
    const Eigen::Vector2d h_lever = f.hessian * lever;
    Eigen::Matrix3d d2r;
    d2r.topLeftCorner<2, 2>() = f.hessian;
    d2r.block<2, 1>(0, 2) = h_lever;
    d2r.block<1, 2>(2, 0) = h_lever.transpose();
    d2r(2, 2) = lever.dot(h_lever) - (rx * f.gradient.x() + ry * f.gradient.y());
    const Eigen::Matrix3d point_hessian = jacobian * jacobian.transpose() + r * d2r;
    e.cost += 0.5 * r * r;
    e.gradient += r * jacobian;
    e.hessian += point_hessian;
    if (r <= max_residual) e.wall_hessian += point_hessian;
  }
  const double n = static_cast<double>(beams.end_in_base.size());
  e.mean_closeness = n > 0 ? 1.0 - residual_sum / n : 0.0;
  // Prior weights are per point so their pull does not fade with more beams.
  const double wt = options_.translation_weight * options_.translation_weight * n;
  const double wr = options_.rotation_weight * options_.rotation_weight * n;
  if (wt > 0.0 || wr > 0.0) {
    const Eigen::Vector3d d(pose.x() - prior.x(), pose.y() - prior.y(), NormalizeAngle(pose.z() - prior.z()));
    const Eigen::Vector3d w(wt, wt, wr);
    e.cost += 0.5 * d.dot(w.cwiseProduct(d));
    e.gradient += w.cwiseProduct(d);
    e.hessian += w.asDiagonal();
  }
  return e;
}

Eigen::Matrix3d ScanRefiner::ToMapInformation(const Eigen::Matrix3d& wall_hessian_in_grid) const {
  // A point on its wall curves the cost by kPeak (1 - kPeak) / sigma^2 per
  // metre^2 across the wall; a measurement with point_sigma has 1 / point_sigma^2.
  const double to_information = options_.sigma_m * options_.sigma_m /
                                (kPeak * (1.0 - kPeak) * options_.point_sigma_m * options_.point_sigma_m);
  // Off the optimum the Hessian can be indefinite: no information there.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(wall_hessian_in_grid);
  const Eigen::Vector3d clamped = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix3d in_grid =
      to_information * eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  // (x, y) in the grid = R (x, y) in the map + t.
  const double c = std::cos(field_->grid_from_map().yaw), s = std::sin(field_->grid_from_map().yaw);
  Eigen::Matrix3d grid_from_map_jacobian;
  grid_from_map_jacobian << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return grid_from_map_jacobian.transpose() * in_grid * grid_from_map_jacobian;
}

double ScanRefiner::MeanCloseness(const ScanBeams& beams, const Pose2& map_from_base) const {
  if (beams.end_in_base.empty()) return 0.0;
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  double sum = 0.0;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    const Eigen::Vector2d p = grid_from_base * e.cast<double>();
    sum += 1.0 - surface_.Value(p.x(), p.y());
  }
  return sum / beams.end_in_base.size();
}

double ScanRefiner::CellCloseness(const ScanBeams& beams, const Pose2& map_from_base) const {
  if (beams.end_in_base.empty()) return 0.0;
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  double sum = 0.0;
  for (const Eigen::Vector2f& e : beams.end_in_base) {
    const Eigen::Vector2d p = grid_from_base * e.cast<double>();
    sum += surface_.CellCloseness(p.x(), p.y());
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
  if (static_cast<int>(beams.end_in_base.size()) < options_.min_points) return Eigen::Matrix3d::Zero();
  const Pose2 grid_from_base = field_->grid_from_map() * map_from_base;
  const Eigen::Vector3d pose(grid_from_base.x, grid_from_base.y, grid_from_base.yaw);
  return ToMapInformation(Evaluate(beams, pose, pose).wall_hessian);
}

RefineSummary ScanRefiner::Refine(const ScanBeams& beams, const Pose2& initial) const {
  RefineSummary summary;
  summary.map_from_base = initial;
  const int n = static_cast<int>(beams.end_in_base.size());
  if (n < options_.min_points) return summary;
  const Pose2 start = field_->grid_from_map() * initial;
  const Eigen::Vector3d prior(start.x, start.y, start.yaw);
  Eigen::Vector3d pose = prior;
  const Evaluation initial_fit = Evaluate(beams, pose, prior);
  Evaluation fit = initial_fit;
  summary.evaluations = 1;
  summary.closeness_before = initial_fit.mean_closeness;
  // Newton's method on the full Hessian: the residual 1 - closeness does not
  // vanish at the optimum (it is quartic in the distance there), so
  // Gauss-Newton's J^T J alone converges only linearly. Negative curvature
  // (a point beyond its wall's inflection) is taken by its magnitude, flat
  // directions by a floor, and a step that does not lower the cost is
  // damped and tried again.
  const double floor = kCurvatureFloor * n * kPeak * (1.0 - kPeak) / (options_.sigma_m * options_.sigma_m);
  const double max_step_m = options_.sigma_m, max_step_rad = options_.sigma_m / 1.0;
  double damping = 0.0;
  int rejections = 0;
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(fit.hessian);
    const Eigen::Vector3d curvature = eigen.eigenvalues().cwiseAbs().cwiseMax(floor).array() + damping;
    Eigen::Vector3d step =
        -eigen.eigenvectors() * (eigen.eigenvectors().transpose() * fit.gradient).cwiseQuotient(curvature);
    const double scale = std::min({1.0, max_step_m / std::max(1e-300, step.head<2>().norm()),
                                   max_step_rad / std::max(1e-300, std::abs(step.z()))});
    step *= scale;
    if (step.head<2>().norm() < kConvergedM && std::abs(step.z()) < kConvergedRad) break;
    if (damping == 0.0 && eigen.eigenvalues().minCoeff() > floor && step.head<2>().norm() < kFinalStepM &&
        std::abs(step.z()) < kFinalStepRad) {
      pose += step;
      break;
    }
    const Eigen::Vector3d trial_pose = pose + step;
    const Evaluation trial = Evaluate(beams, trial_pose, prior);
    ++summary.evaluations;
    if (trial.cost < fit.cost) {
      pose = trial_pose;
      fit = trial;
      damping *= 0.1;
      rejections = 0;
    } else {
      if (++rejections >= kMaxRejections) break;
      damping =
          damping > 0.0 ? 10.0 * damping : 0.01 * std::max(floor, eigen.eigenvalues().cwiseAbs().maxCoeff());
    }
  }
  const Pose2 refined =
      field_->grid_from_map().inverse() * Pose2(pose.x(), pose.y(), NormalizeAngle(pose.z()));
  const Pose2 correction = initial.inverse() * refined;
  if (std::hypot(correction.x, correction.y) > options_.max_correction_m ||
      std::abs(correction.yaw) > options_.max_correction_rad) {
    summary.status = RefineStatus::kTooFar;
    return summary;
  }
  summary.closeness_after = fit.mean_closeness;
  if (!(summary.closeness_after >= summary.closeness_before)) {
    summary.status = RefineStatus::kNoImprovement;
    summary.information = ToMapInformation(initial_fit.wall_hessian);
    return summary;
  }
  summary.status = RefineStatus::kOk;
  summary.map_from_base = refined;
  summary.information = ToMapInformation(fit.wall_hessian);
  return summary;
}

}  // namespace twintag::localization
