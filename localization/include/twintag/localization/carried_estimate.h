#pragma once
// The estimate carried from scan to scan, one of the localizer's parts:
// moved by the odometry, fused with the tag fixes, and corrected by each
// scan's refinement only along the directions the scan constrains
// (scan_refiner.h); where it does not (a corridor's axis), the odometry
// carries it and its covariance grows. Whether the filter or the carried
// estimate wins when they disagree is the localizer's.

#include <Eigen/Core>
#include <optional>

#include "twintag/common/pose2.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/learnt_odometry.h"
#include "twintag/localization/scan_refiner.h"
#include "twintag/localization/sensor_model.h"

namespace twintag::localization {

// Position standard deviations along the axes of a pose covariance's (x, y) block.
struct PositionSigma {
  double major = 0.0;
  double minor = 0.0;
};
PositionSigma PositionSigmas(const Eigen::Matrix3d& covariance);

// a - b with the yaw wrapped: (dx, dy, dyaw).
Eigen::Vector3d PoseDifference(const Pose2& a, const Pose2& b);

class CarriedEstimate {
 public:
  explicit CarriedEstimate(const RefineParams& params) : params_(params) {}

  bool active() const { return pose_.has_value(); }
  const std::optional<Pose2>& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  // Less certain than degraded_sigma along some direction: the scans no
  // longer constrain it and the odometry carries it.
  bool degraded() const { return pose_ && PositionSigmas(covariance_).major > params_.degraded_sigma; }
  // The directions the last scan left to the odometry (a projector, yaw
  // scaled by the lever arm): only those are searched when constrained again.
  const Eigen::Matrix3d& free_directions() const { return previous_free_; }

  void Forget() { pose_.reset(); }
  // A start from the filter's best cluster.
  void StartAt(const Pose2& map_from_base, const Eigen::Matrix3d& covariance);
  // Moved by the odometry since its last scan to `odom_at_scan`, grown by
  // the odometry's noise when it is known, else by the motion model's
  // spread over the same motion.
  void Carry(const Pose2& odom_at_scan, const LearntOdometry& odometry, const Eigen::Matrix3d& motion_spread);
  // This scan's odometry, from which the next Carry moves it.
  void SetOdometryAtScan(const Pose2& odom_at_scan) { odom_at_scan_ = odom_at_scan; }
  // A measurement in information form (a tag fix: it may say nothing along some directions).
  void Fuse(const Pose2& measured, const Eigen::Matrix3d& information);
  // The scan's refinement, taken where it constrains the pose better than
  // refine_constrained_sigma and is the only place along it that fits.
  void TakeConstrained(const Pose2& refined, const Eigen::Matrix3d& information, const ScanRefiner& refiner,
                       const ScanBeams& beams);
  // The scan is done: the next compares with the covariance it left.
  void EndScan() { previous_covariance_ = covariance_; }

 private:
  RefineParams params_;
  std::optional<Pose2> pose_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  // With the odometry's noise known, its covariance with the odometry's scale.
  Eigen::Vector3d with_scale_ = Eigen::Vector3d::Zero();
  Pose2 odom_at_scan_;
  Eigen::Matrix3d previous_covariance_ = Eigen::Matrix3d::Zero();  // covariance_ at the last scan.
  Eigen::Matrix3d previous_free_ = Eigen::Matrix3d::Identity();
};

}  // namespace twintag::localization
