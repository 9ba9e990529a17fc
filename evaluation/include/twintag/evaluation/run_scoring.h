#pragma once
// Scoring a localization run against ground truth: the first-fix error, ATE
// over the poses the localizer called tracking, the time it was confidently
// wrong, and what happened around each kidnap. Fed step by step by the
// replay; knows nothing of how the run was produced.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/enum_names.h"
#include "twintag/common/trajectory.h"
#include "twintag/common/truth_kidnaps.h"

namespace twintag::evaluation {

enum class ScoringStatus {
  kScored,   // Against the dataset's ground truth.
  kNoTruth,  // The dataset has none.
  kSkipped,  // It has some that cannot be read (the reason says which file).
};
inline constexpr EnumName<ScoringStatus> kScoringStatusNames[] = {
    {ScoringStatus::kScored, "scored"},
    {ScoringStatus::kNoTruth, "no_truth"},
    {ScoringStatus::kSkipped, "skipped"},
};
inline const char* ScoringStatusName(ScoringStatus status) { return NameOf(kScoringStatusNames, status); }

struct KidnapOutcome {
  double t_start = 0.0;
  double t_end = 0.0;
  std::optional<double> detected_t;   // First lost / relocalized after t_start.
  std::optional<double> next_fix_t;   // First ok dual/multi-tag fix after t_end.
  std::optional<double> recovered_t;  // First tracking with error < kRecoveredM after t_end.
};

struct RunScore {
  std::optional<double> first_fix_error_m;
  std::optional<double> first_fix_error_deg;
  std::optional<double> ate_rmse_m;  // Over the poses followed (state tracking or doubtful).
  std::optional<double> ate_max_m;
  std::optional<double> ate_rmse_outside_kidnaps_m;  // From each pick-up until recovered.
  // Over the poses claimed (state tracking, not doubtful), outside kidnaps.
  std::optional<double> ate_rmse_tracking_only_m;
  std::optional<double> yaw_rmse_deg;
  double confidently_wrong_s = 0.0;  // State tracking, error > kConfidentlyWrongM.
  // The stricter honesty figure: state tracking, error > kStrictWrongM (what
  // a navigation stack would already act wrongly on).
  double tracking_error_above_0_2m_s = 0.0;
  double tracking_s = 0.0;
  // State doubtful (followed, not claimed): how long, and how long of it the
  // error was above kStrictWrongM (what the doubt caught).
  double doubtful_s = 0.0;
  double doubtful_error_above_0_2m_s = 0.0;
  // Followed while the localizer said degraded (its covariance wide along
  // some direction), and the worst error on the scans it did not (outside
  // kidnaps, as the NEES below).
  double degraded_s = 0.0;
  std::optional<double> max_error_not_degraded_m;
  // Mean squared position error over the tracked scans' covariance, along
  // its major and minor axes (ideal 1 each; along and across a corridor).
  std::optional<double> position_nees_major;
  std::optional<double> position_nees_minor;
  std::vector<KidnapOutcome> kidnaps;
};

class RunScorer {
 public:
  static constexpr double kConfidentlyWrongM = 0.5;
  static constexpr double kRecoveredM = 0.2;
  static constexpr double kStrictWrongM = 0.2;

  RunScorer(std::vector<TimedPose2> truth, const std::vector<KidnapInterval>& kidnaps);

  // The localizer started (from tags, a given pose or a converged global
  // cloud); the first start inside the truth's span is the first fix.
  void OnInitialized(double t, const Pose2& map_from_base);
  // Every scan; dt is the time until the next one. map_from_base only when
  // the localizer has a pose.
  // covariance: of map_from_base (x, y, yaw), when the localizer gives one.
  // followed: state tracking or doubtful (doubtful: the localizer does not
  // claim the pose; scored for accuracy, not for the honesty times).
  void OnScan(double t, double dt, bool followed, const std::optional<Pose2>& map_from_base, bool became_lost,
              bool degraded = false, const std::optional<Eigen::Matrix3d>& covariance = std::nullopt,
              bool doubtful = false);
  void OnTagFix(double t, bool fix_ok, bool relocalized);

  // Warnings (e.g. no pose inside the truth's span) are appended.
  RunScore Finish(std::vector<std::string>* warnings) const;

 private:
  std::vector<TimedPose2> truth_;
  RunScore score_;
  bool first_fix_scored_ = false;
  std::vector<TimedPose2> tracked_;
  std::vector<TimedPose2> claimed_;  // State tracking only.
  struct ScanError {
    double t = 0.0;
    double error_m = 0.0;
    bool degraded = false;
    std::optional<double> nees_major, nees_minor;
  };
  std::vector<ScanError> errors_;  // Tracked scans inside the truth's span.
};

}  // namespace twintag::evaluation
