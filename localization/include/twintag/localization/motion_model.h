#pragma once
// Odometry motion models (Thrun et al., Probabilistic Robotics 5.4, with
// nav2's alpha1..alpha5): each particle moves by the odometry increment
// between two odom_from_base poses, perturbed by noise that grows with the
// rotation and translation of the increment.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "twintag/localization/particle.h"

namespace twintag::localization {

struct MotionNoise {
  double alpha1 = 0.2;  // Rotation from rotation.
  double alpha2 = 0.2;  // Rotation from translation.
  double alpha3 = 0.2;  // Translation from translation.
  double alpha4 = 0.2;  // Translation from rotation.
  double alpha5 = 0.2;  // Strafe from translation (omni).
};

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual void Sample(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
                      std::vector<Particle>* particles, std::mt19937_64* rng) const = 0;
  // The spread Sample gives a pose heading `heading_in_map`, to first order:
  // what a single estimate carried by the odometry should add to its covariance.
  virtual Eigen::Matrix3d Covariance(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
                                     double heading_in_map) const = 0;
};

// rotate - translate - rotate decomposition.
class DiffDriveMotionModel final : public MotionModel {
 public:
  explicit DiffDriveMotionModel(const MotionNoise& noise) : noise_(noise) {}
  void Sample(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
              std::vector<Particle>* particles, std::mt19937_64* rng) const override;
  Eigen::Matrix3d Covariance(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
                             double heading_in_map) const override;

 private:
  struct Increment {
    double rot1 = 0, trans = 0, rot2 = 0, sd_rot1 = 0, sd_trans = 0, sd_rot2 = 0;
  };
  Increment Decompose(const Pose2& before, const Pose2& after) const;
  MotionNoise noise_;
};

// Translation along the travel bearing, a sideways (strafe) term and a rotation.
class OmniMotionModel final : public MotionModel {
 public:
  explicit OmniMotionModel(const MotionNoise& noise) : noise_(noise) {}
  void Sample(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
              std::vector<Particle>* particles, std::mt19937_64* rng) const override;
  Eigen::Matrix3d Covariance(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
                             double heading_in_map) const override;

 private:
  struct Increment {
    double trans = 0, rot = 0, bearing = 0, sd_trans = 0, sd_rot = 0, sd_strafe = 0;
  };
  Increment Decompose(const Pose2& before, const Pose2& after) const;
  MotionNoise noise_;
};

}  // namespace twintag::localization
