#include "twintag/localization/odometry_error_model.h"

#include <cmath>

namespace twintag::localization {

void OdometryErrorModel::Carry(const Pose2& scaled_step, double scale, double scale_variance,
                               Pose2* map_from_base, CarriedUncertainty* uncertainty) const {
  const double c = std::cos(map_from_base->yaw), s = std::sin(map_from_base->yaw);
  const Eigen::Vector2d step_in_map(c * scaled_step.x - s * scaled_step.y,
                                    s * scaled_step.x + c * scaled_step.y);
  const double distance = step_in_map.norm();
  const double turn = std::abs(NormalizeAngle(scaled_step.yaw));
  // d(pose after) / d(pose before): a heading error swings the step.
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -step_in_map.y();
  F(1, 2) = step_in_map.x();
  // d(pose after) / d(scale): the step's unscaled translation.
  Eigen::Vector3d J = Eigen::Vector3d::Zero();
  J.head<2>() = step_in_map / scale;
  // The random walks along and across the step's direction (the heading's
  // when standing or turning in place).
  const Eigen::Vector2d along =
      distance > 1e-9 ? Eigen::Vector2d(step_in_map / distance) : Eigen::Vector2d(c, s);
  const Eigen::Vector2d across(-along.y(), along.x());
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q.topLeftCorner<2, 2>() =
      params_.along_per_sqrt_m * params_.along_per_sqrt_m * distance * along * along.transpose() +
      params_.lateral_per_sqrt_m * params_.lateral_per_sqrt_m * distance * across * across.transpose();
  Q(2, 2) = params_.yaw_per_sqrt_m * params_.yaw_per_sqrt_m * distance +
            params_.yaw_per_sqrt_rad * params_.yaw_per_sqrt_rad * turn;
  const Eigen::Vector3d Fc = F * uncertainty->with_scale;
  Eigen::Matrix3d P = F * uncertainty->covariance * F.transpose() + Fc * J.transpose() + J * Fc.transpose() +
                      scale_variance * J * J.transpose() + Q;
  uncertainty->covariance = 0.5 * (P + P.transpose());
  uncertainty->with_scale = Fc + scale_variance * J;
  *map_from_base = *map_from_base * scaled_step;
}

}  // namespace twintag::localization
