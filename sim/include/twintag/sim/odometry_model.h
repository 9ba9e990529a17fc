#pragma once
// Wheel odometry: the true body-frame motion corrupted by a random walk whose
// variance grows with distance and rotation, plus slow systematic biases.

#include <random>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/sim/trajectory_generator.h"
#include "twintag/sim/world.h"

namespace twintag::sim {

class OdometryModel {
 public:
  OdometryModel(const OdometryNoise& noise, DriveType drive) : noise_(noise), drive_(drive) {}
  // The increment odometry reports for a true body-frame increment.
  Pose2 Corrupt(const Pose2& true_increment, std::mt19937_64& rng) const;

 private:
  OdometryNoise noise_;
  DriveType drive_;
};

// Integrates the corrupted increments along the truth (teleports are not
// seen) and samples odom_from_base at `rate_hz`, starting at the identity.
std::vector<OdomSample> SimulateOdometry(const TruthTrajectory& truth, const OdometrySim& spec,
                                         DriveType drive, std::mt19937_64& rng);

}  // namespace twintag::sim
