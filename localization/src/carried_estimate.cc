#include "twintag/localization/carried_estimate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace twintag::localization {
namespace {

// Yaw against position when deciding which directions a scan constrains.
constexpr double kLeverArmM = 1.0;
// Re-acquiring a direction: candidates every 2 cm within 3 sigma of the
// carried estimate (at most 1.5 m), more than 10 cm from the refined pose;
// one whose cell closeness comes within 0.003 (less than one of 180 beams on
// a wall) of the refined pose's makes the scan ambiguous along it.
constexpr double kAmbiguitySearchSigmas = 3.0;
constexpr double kAmbiguitySearchMaxM = 1.5;
constexpr double kAmbiguityStepM = 0.02;
constexpr double kAmbiguityExclusionM = 0.1;
constexpr double kAmbiguityMargin = 0.003;

Pose2 Moved(const Pose2& pose, const Eigen::Vector3d& step) {
  return Pose2(pose.x + step.x(), pose.y + step.y(), NormalizeAngle(pose.yaw + step.z()));
}

}  // namespace

PositionSigma PositionSigmas(const Eigen::Matrix3d& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance.topLeftCorner<2, 2>());
  return {std::sqrt(std::max(0.0, eigen.eigenvalues()[1])), std::sqrt(std::max(0.0, eigen.eigenvalues()[0]))};
}

Eigen::Vector3d PoseDifference(const Pose2& a, const Pose2& b) {
  return Eigen::Vector3d(a.x - b.x, a.y - b.y, NormalizeAngle(a.yaw - b.yaw));
}

void CarriedEstimate::StartAt(const Pose2& map_from_base, const Eigen::Matrix3d& covariance) {
  pose_ = map_from_base;
  covariance_ = covariance;
  with_scale_.setZero();
  previous_covariance_ = covariance;
  previous_free_.setIdentity();
}

void CarriedEstimate::Carry(const Pose2& odom_at_scan, const LearntOdometry& odometry,
                            const Eigen::Matrix3d& motion_spread) {
  const Pose2 odom_step = odom_at_scan_.inverse() * odom_at_scan;
  if (odometry.noise_source() != LearntOdometry::NoiseSource::kAlphas) {
    CarriedUncertainty carried{covariance_, with_scale_};
    odometry.error_model().Carry(odom_step, odometry.scale(), odometry.ScaleVariance(), &*pose_, &carried);
    covariance_ = carried.covariance;
    with_scale_ = carried.with_scale;
  } else {
    *pose_ = *pose_ * odom_step;
    covariance_ += motion_spread;
  }
}

void CarriedEstimate::Fuse(const Pose2& measured, const Eigen::Matrix3d& information) {
  // Information form: the measurement may say nothing along some directions.
  const Eigen::Matrix3d prior_information =
      (covariance_ + 1e-12 * Eigen::Matrix3d::Identity()).ldlt().solve(Eigen::Matrix3d::Identity());
  Eigen::Matrix3d posterior = (prior_information + information).ldlt().solve(Eigen::Matrix3d::Identity());
  posterior = 0.5 * (posterior + posterior.transpose()).eval();
  const Eigen::Vector3d step = posterior * information * PoseDifference(measured, *pose_);
  pose_ = Moved(*pose_, step);
  covariance_ = posterior;
  with_scale_ = posterior * prior_information * with_scale_;
}

void CarriedEstimate::TakeConstrained(const Pose2& refined, const Eigen::Matrix3d& information,
                                      const ScanRefiner& refiner, const ScanBeams& beams) {
  // Successive scans see the same walls with the same map errors: they are
  // not independent measurements to accumulate. Where a scan constrains the
  // pose it replaces the carried estimate (and its covariance); where it
  // does not (its information there is below 1 / refine_constrained_sigma^2), the
  // carried estimate stays. Yaw is scaled by a 1 m lever arm to compare.
  const Eigen::Vector3d scale(1.0, 1.0, 1.0 / kLeverArmM);
  const Eigen::Matrix3d scaled = scale.asDiagonal() * information * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scaled);
  const double min_information = 1.0 / (params_.refine_constrained_sigma * params_.refine_constrained_sigma);
  const Eigen::Vector3d correction = scale.asDiagonal() * PoseDifference(refined, *pose_);
  Eigen::Matrix3d constrained = Eigen::Matrix3d::Zero(), constrained_covariance = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d scaled_previous = scale.asDiagonal() * previous_covariance_ * scale.asDiagonal();
  const Eigen::Matrix3d scaled_carried = scale.asDiagonal() * covariance_ * scale.asDiagonal();
  const Eigen::Vector3d unscale_vector = scale.cwiseInverse();
  for (int k = 0; k < 3; ++k) {
    if (!(eigen.eigenvalues()[k] >= min_information)) continue;
    const Eigen::Vector3d u = eigen.eigenvectors().col(k);
    // A direction the last scans left to the odometry, constrained again:
    // is this the only place along it that fits (a panel in front of an
    // end wall fits one place too early as well as the right one)?
    if (u.dot(previous_free_ * u) > 0.5 &&
        std::sqrt(std::max(0.0, u.dot(scaled_previous * u))) > params_.degraded_sigma) {
      const double carried_sigma = std::sqrt(std::max(0.0, u.dot(scaled_carried * u)));
      const double fit = refiner.CellCloseness(beams, refined);
      const double alternative =
          refiner.BestAlternativeAlong(beams, refined, unscale_vector.cwiseProduct(u),
                                       std::min(kAmbiguitySearchSigmas * carried_sigma, kAmbiguitySearchMaxM),
                                       kAmbiguityStepM, kAmbiguityExclusionM);
      if (alternative >= fit - kAmbiguityMargin) continue;  // Ambiguous: left to the odometry.
    }
    constrained += u * u.transpose();
    // A move of more than 3 sigma may not have converged yet (a few
    // iterations on a shallow slope): as uncertain as twice the move (a move
    // of 4 cm on re-acquiring a wall 12 m away left 7 cm).
    const double variance = 1.0 / eigen.eigenvalues()[k];
    const double moved = u.dot(correction);
    constrained_covariance +=
        u * u.transpose() *
        (moved * moved > 9.0 * variance ? std::max(variance, 4.0 * moved * moved) : variance);
  }
  const Eigen::Matrix3d free = Eigen::Matrix3d::Identity() - constrained;
  previous_free_ = free;
  const Eigen::Matrix3d unscale = scale.cwiseInverse().asDiagonal();
  const Eigen::Vector3d step = unscale * constrained * correction;
  pose_ = Moved(*pose_, step);
  covariance_ = unscale * (constrained_covariance + free * scaled_carried * free) * unscale;
  // What the scan fixed no longer depends on the odometry's scale.
  with_scale_ = unscale * free * scale.asDiagonal() * with_scale_;
}

}  // namespace twintag::localization
