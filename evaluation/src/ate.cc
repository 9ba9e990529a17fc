#include "twintag/evaluation/ate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twintag/common/angles.h"

namespace twintag::evaluation {

std::vector<TimedPose2> ToPose2(const std::vector<TimedPose3>& poses) {
  std::vector<TimedPose2> out;
  out.reserve(poses.size());
  for (const TimedPose3& p : poses) out.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  return out;
}

AteResult ComputeAte(const std::vector<TimedPose2>& truth, const std::vector<TimedPose2>& estimate,
                     AteAlignment alignment) {
  AteResult result;
  std::vector<Pose2> truth_at, estimated;
  for (const TimedPose2& e : estimate) {
    const std::optional<Pose2> t = InterpolatePose(truth, e.t);
    if (!t) {
      ++result.unmatched;
      continue;
    }
    truth_at.push_back(*t);
    estimated.push_back(e.pose);
    result.times.push_back(e.t);
  }
  result.matched = static_cast<int>(estimated.size());
  if (result.matched == 0)
    throw std::invalid_argument("no estimated pose lies within the ground truth's time span");
  if (alignment == AteAlignment::kSe2) {
    // Closed-form 2D rigid alignment of the positions (Umeyama, no scale).
    Eigen::Vector2d mt = Eigen::Vector2d::Zero(), me = Eigen::Vector2d::Zero();
    for (int i = 0; i < result.matched; ++i) {
      mt += truth_at[i].translation();
      me += estimated[i].translation();
    }
    mt /= result.matched;
    me /= result.matched;
    double sxx = 0.0, sxy = 0.0;
    for (int i = 0; i < result.matched; ++i) {
      const Eigen::Vector2d a = estimated[i].translation() - me;
      const Eigen::Vector2d b = truth_at[i].translation() - mt;
      sxx += a.dot(b);
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    const double yaw = std::atan2(sxy, sxx);
    const Eigen::Vector2d t = mt - Pose2(0, 0, yaw).rotation() * me;
    result.truth_from_estimate = Pose2(t.x(), t.y(), yaw);
  }
  double sum_sq = 0.0, yaw_sq = 0.0;
  for (int i = 0; i < result.matched; ++i) {
    const Pose2 aligned = result.truth_from_estimate * estimated[i];
    const double e = (aligned.translation() - truth_at[i].translation()).norm();
    result.errors_m.push_back(e);
    sum_sq += e * e;
    const double dyaw = NormalizeAngle(aligned.yaw - truth_at[i].yaw);
    yaw_sq += dyaw * dyaw;
  }
  result.rmse_m = std::sqrt(sum_sq / result.matched);
  result.yaw_rmse_deg = DegFromRad(std::sqrt(yaw_sq / result.matched));
  std::vector<double> sorted = result.errors_m;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  result.median_m = sorted[sorted.size() / 2];
  result.max_m = *std::max_element(result.errors_m.begin(), result.errors_m.end());
  return result;
}

}  // namespace twintag::evaluation
