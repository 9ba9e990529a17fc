#include "twintag/evaluation/run_scoring.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twintag/common/angles.h"
#include "twintag/evaluation/ate.h"

namespace twintag::evaluation {

RunScorer::RunScorer(std::vector<TimedPose2> truth, const std::vector<KidnapInterval>& kidnaps)
    : truth_(std::move(truth)) {
  for (const KidnapInterval& k : kidnaps) score_.kidnaps.push_back({k.t_start, k.t_end, {}, {}, {}});
}

void RunScorer::OnInitialized(double t, const Pose2& map_from_base) {
  if (first_fix_scored_) return;
  const std::optional<Pose2> truth = InterpolatePose(truth_, t);
  if (!truth) return;
  score_.first_fix_error_m = std::hypot(map_from_base.x - truth->x, map_from_base.y - truth->y);
  score_.first_fix_error_deg = DegFromRad(std::abs(NormalizeAngle(map_from_base.yaw - truth->yaw)));
  first_fix_scored_ = true;
}

void RunScorer::OnScan(double t, double dt, bool followed, const std::optional<Pose2>& map_from_base,
                       bool became_lost, bool degraded, const std::optional<Eigen::Matrix3d>& covariance,
                       bool doubtful) {
  if (became_lost) {
    for (KidnapOutcome& k : score_.kidnaps) {
      if (!k.detected_t && t >= k.t_start) k.detected_t = t;
    }
  }
  if (!map_from_base) return;
  if (followed) tracked_.push_back({t, *map_from_base});
  if (followed && !doubtful) claimed_.push_back({t, *map_from_base});
  const std::optional<Pose2> truth = InterpolatePose(truth_, t);
  if (!truth || !followed) return;
  const double error = std::hypot(map_from_base->x - truth->x, map_from_base->y - truth->y);
  if (doubtful) {
    score_.doubtful_s += dt;
    if (error > kStrictWrongM) score_.doubtful_error_above_0_2m_s += dt;
  } else {
    score_.tracking_s += dt;
    if (error > kConfidentlyWrongM) score_.confidently_wrong_s += dt;
    if (error > kStrictWrongM) score_.tracking_error_above_0_2m_s += dt;
  }
  if (degraded) score_.degraded_s += dt;
  ScanError e{t, error, degraded, std::nullopt, std::nullopt};
  if (covariance) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance->topLeftCorner<2, 2>());
    const Eigen::Vector2d error_xy(map_from_base->x - truth->x, map_from_base->y - truth->y);
    const Eigen::Vector2d along = eigen.eigenvectors().transpose() * error_xy;
    if (eigen.eigenvalues()[0] > 0.0) {
      e.nees_minor = along[0] * along[0] / eigen.eigenvalues()[0];
      e.nees_major = along[1] * along[1] / eigen.eigenvalues()[1];
    }
  }
  errors_.push_back(e);
  for (KidnapOutcome& k : score_.kidnaps) {
    if (!k.recovered_t && t >= k.t_end && error < kRecoveredM) k.recovered_t = t;
  }
}

void RunScorer::OnTagFix(double t, bool fix_ok, bool relocalized) {
  for (KidnapOutcome& k : score_.kidnaps) {
    if (fix_ok && !k.next_fix_t && t >= k.t_end) k.next_fix_t = t;
    if (relocalized && !k.detected_t && t >= k.t_start) k.detected_t = t;
  }
}

RunScore RunScorer::Finish(std::vector<std::string>* warnings) const {
  RunScore score = score_;
  // Outside kidnaps (from each pick-up until recovered): the carry itself is
  // scored by the kidnap outcomes.
  const auto inside_kidnap = [&](double t) {
    for (const KidnapOutcome& k : score.kidnaps) {
      if (t >= k.t_start && t <= (k.recovered_t ? *k.recovered_t : 1e300)) return true;
    }
    return false;
  };
  double nees_major_sum = 0.0, nees_minor_sum = 0.0;
  int nees_count = 0;
  for (const ScanError& e : errors_) {
    if (inside_kidnap(e.t)) continue;
    if (!e.degraded)
      score.max_error_not_degraded_m = std::max(score.max_error_not_degraded_m.value_or(0.0), e.error_m);
    if (e.nees_major) {
      nees_major_sum += *e.nees_major;
      nees_minor_sum += *e.nees_minor;
      ++nees_count;
    }
  }
  if (nees_count > 0) {
    score.position_nees_major = nees_major_sum / nees_count;
    score.position_nees_minor = nees_minor_sum / nees_count;
  }
  if (tracked_.empty()) return score;
  try {
    const AteResult ate = ComputeAte(truth_, tracked_, AteAlignment::kNone);
    score.ate_rmse_m = ate.rmse_m;
    score.ate_max_m = ate.max_m;
    score.yaw_rmse_deg = ate.yaw_rmse_deg;
    // One kidnap's few wrong scans must not hide the tracking accuracy.
    std::vector<TimedPose2> outside;
    for (const TimedPose2& p : tracked_) {
      if (!inside_kidnap(p.t)) outside.push_back(p);
    }
    if (!outside.empty())
      score.ate_rmse_outside_kidnaps_m = ComputeAte(truth_, outside, AteAlignment::kNone).rmse_m;
    std::vector<TimedPose2> claimed;
    for (const TimedPose2& p : claimed_) {
      if (!inside_kidnap(p.t)) claimed.push_back(p);
    }
    if (!claimed.empty())
      score.ate_rmse_tracking_only_m = ComputeAte(truth_, claimed, AteAlignment::kNone).rmse_m;
  } catch (const std::invalid_argument&) {
    warnings->push_back("no pose inside the ground truth's time span");
  }
  return score;
}

}  // namespace twintag::evaluation
