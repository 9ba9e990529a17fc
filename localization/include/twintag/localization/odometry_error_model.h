#pragma once
// How an estimate carried by the odometry alone grows uncertain, when the
// odometry's own noise is known (the commissioning drive learns it): its
// random walks, and the error of its distance scale, which is the same on
// every step and so grows the error with the distance driven rather than
// its square root. The pose's covariance and its cross-covariance with the
// scale are carried together (an extended Kalman prediction whose state is
// the pose and the scale, the scale itself not estimated here).

#include <Eigen/Core>

#include "twintag/common/pose2.h"

namespace twintag::localization {

struct OdometryErrorParams {
  double along_per_sqrt_m = 0.0;  // Standard deviations over 1 m driven...
  double lateral_per_sqrt_m = 0.0;
  double yaw_per_sqrt_m = 0.0;
  double yaw_per_sqrt_rad = 0.0;  // ...or 1 rad turned.
};

// The carried estimate's uncertainty: the pose's covariance (map frame, x y
// yaw) and its covariance with the odometry's distance scale.
struct CarriedUncertainty {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d with_scale = Eigen::Vector3d::Zero();
};

class OdometryErrorModel {
 public:
  explicit OdometryErrorModel(const OdometryErrorParams& params) : params_(params) {}

  const OdometryErrorParams& params() const { return params_; }

  // Moves `map_from_base` by `scaled_step` (the odometry's increment in the
  // base frame, already multiplied by `scale`) and grows `uncertainty` to
  // first order; `scale_variance` is the scale's variance now.
  void Carry(const Pose2& scaled_step, double scale, double scale_variance, Pose2* map_from_base,
             CarriedUncertainty* uncertainty) const;

 private:
  OdometryErrorParams params_;
};

}  // namespace twintag::localization
