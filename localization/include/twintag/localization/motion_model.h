#pragma once
// Odometry motion models (Thrun et al., Probabilistic Robotics 5.4, with
// nav2's alpha1..alpha5): each particle moves by the odometry increment
// between two odom_from_base poses, perturbed by noise that grows with the
// rotation and translation of the increment.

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
};

// rotate - translate - rotate decomposition.
class DiffDriveMotionModel final : public MotionModel {
 public:
  explicit DiffDriveMotionModel(const MotionNoise& noise) : noise_(noise) {}
  void Sample(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
              std::vector<Particle>* particles, std::mt19937_64* rng) const override;

 private:
  MotionNoise noise_;
};

// Translation along the travel bearing, a sideways (strafe) term and a rotation.
class OmniMotionModel final : public MotionModel {
 public:
  explicit OmniMotionModel(const MotionNoise& noise) : noise_(noise) {}
  void Sample(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after,
              std::vector<Particle>* particles, std::mt19937_64* rng) const override;

 private:
  MotionNoise noise_;
};

}  // namespace twintag::localization
