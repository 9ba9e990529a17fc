#pragma once
// Absolute trajectory error of an estimate against ground truth: each
// estimated pose is compared with the truth interpolated at its timestamp.

#include <string>
#include <vector>

#include "twintag/common/trajectory.h"

namespace twintag::evaluation {

enum class AteAlignment { kNone, kSe2 };

struct AteResult {
  int matched = 0;
  int unmatched = 0;  // Estimated poses outside the truth's time span.
  double rmse_m = 0.0;
  double median_m = 0.0;
  double max_m = 0.0;
  double yaw_rmse_deg = 0.0;
  Pose2 truth_from_estimate;     // The alignment used (identity for kNone).
  std::vector<double> errors_m;  // Per matched pose, in estimate order.
  std::vector<double> times;
};

// Throws std::invalid_argument when no pose can be matched.
AteResult ComputeAte(const std::vector<TimedPose2>& truth, const std::vector<TimedPose2>& estimate,
                     AteAlignment alignment);

std::vector<TimedPose2> ToPose2(const std::vector<TimedPose3>& poses);

}  // namespace twintag::evaluation
