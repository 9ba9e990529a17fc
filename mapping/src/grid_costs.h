#pragma once
// The Ceres cost functors of the mapping front end's scan refinement on a
// probability grid: a 2D pose fitted to one scan (the localizer's refinement
// is Newton's method on its own surface, localization/closeness_surface.h).
// Private to the map builder: Ceres stays out of every public header.

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <Eigen/Core>
#include <vector>

#include "twintag/common/angles.h"

namespace twintag::mapping {

// Residual per point: weight * the bicubic-interpolated grid value where the
// pose (x, y, yaw) places the point, in the grid's metric frame (cell
// (col, row) centred at ((col + 0.5) r, (row + 0.5) r)). Grid is a
// ceres::BiCubicInterpolator's grid type.
template <typename Grid>
class GridPointsCost {
 public:
  GridPointsCost(const ceres::BiCubicInterpolator<Grid>& interpolator, double resolution,
                 const std::vector<Eigen::Vector2f>& points_in_base, double weight)
      : interpolator_(interpolator),
        inv_resolution_(1.0 / resolution),
        points_(points_in_base),
        weight_(weight) {}

  template <typename T>
  bool operator()(const T* const grid_from_base, T* residuals) const {
    const T c = ceres::cos(grid_from_base[2]), s = ceres::sin(grid_from_base[2]);
    for (size_t i = 0; i < points_.size(); ++i) {
      const T px(static_cast<double>(points_[i].x())), py(static_cast<double>(points_[i].y()));
      const T x = c * px - s * py + grid_from_base[0];
      const T y = s * px + c * py + grid_from_base[1];
      interpolator_.Evaluate(y * inv_resolution_ - 0.5, x * inv_resolution_ - 0.5, &residuals[i]);
      residuals[i] *= T(weight_);
    }
    return true;
  }

  static ceres::CostFunction* Create(const ceres::BiCubicInterpolator<Grid>& interpolator, double resolution,
                                     const std::vector<Eigen::Vector2f>& points_in_base, double weight) {
    return new ceres::AutoDiffCostFunction<GridPointsCost, ceres::DYNAMIC, 3>(
        new GridPointsCost(interpolator, resolution, points_in_base, weight),
        static_cast<int>(points_in_base.size()));
  }

 private:
  const ceres::BiCubicInterpolator<Grid>& interpolator_;
  double inv_resolution_;
  const std::vector<Eigen::Vector2f>& points_;
  double weight_;
};

// Soft prior: weighted difference of (x, y, yaw) to the prior pose, the yaw
// difference wrapped to (-pi, pi].
class PosePriorCost {
 public:
  PosePriorCost(double x, double y, double yaw, double translation_weight, double rotation_weight)
      : prior_{x, y, yaw}, translation_weight_(translation_weight), rotation_weight_(rotation_weight) {}

  template <typename T>
  bool operator()(const T* const pose, T* residuals) const {
    residuals[0] = T(translation_weight_) * (pose[0] - T(prior_[0]));
    residuals[1] = T(translation_weight_) * (pose[1] - T(prior_[1]));
    T d = pose[2] - T(prior_[2]);
    while (d > T(kPi)) d -= T(2.0 * kPi);
    while (d < T(-kPi)) d += T(2.0 * kPi);
    residuals[2] = T(rotation_weight_) * d;
    return true;
  }

  static ceres::CostFunction* Create(double x, double y, double yaw, double translation_weight,
                                     double rotation_weight) {
    return new ceres::AutoDiffCostFunction<PosePriorCost, 3, 3>(
        new PosePriorCost(x, y, yaw, translation_weight, rotation_weight));
  }

 private:
  double prior_[3];
  double translation_weight_;
  double rotation_weight_;
};

}  // namespace twintag::mapping
