#include "twintag/evaluation/relation_scan_check.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "time_index.h"
#include "twintag/common/errors.h"

namespace twintag::evaluation {

std::string RelationScanCheckOptions::Check() const {
  const std::string alignment_error = alignment.Check();
  if (!alignment_error.empty()) return "alignment: " + alignment_error;
  if (!(max_gap_s > 0.0)) return "max_gap_s must be > 0";
  if (!(time_tolerance_s >= 0.0)) return "time_tolerance_s must be >= 0";
  if (!(odometry_equal_m >= 0.0)) return "odometry_equal_m must be >= 0";
  return "";
}

RelationScanCheckResult CheckRelationsAgainstScans(const Dataset& dataset,
                                                   const std::vector<TimedPose2>& poses,
                                                   const std::vector<Relation>& relations,
                                                   const RelationScanCheckOptions& options,
                                                   const std::string& poses_file) {
  const std::string error = options.Check();
  if (!error.empty()) throw InputError({poses_file, 0, ""}, "relation scan check: " + error);
  const TimeIndex scans_by_time(dataset.scans, [](const Scan& s) { return s.t; });
  const TimeIndex poses_by_time(poses, [](const TimedPose2& p) { return p.t; });
  const bool has_odometry = dataset.scan_odometry.has_value();

  std::map<long, AlignmentTarget> targets;  // Per scan index, made once.
  const auto target_of = [&](long scan) -> const AlignmentTarget& {
    auto it = targets.find(scan);
    if (it == targets.end()) {
      it = targets
               .emplace(scan, AlignmentTarget(ScanPointsInBase(dataset.scans[scan], dataset.info.laser,
                                                               options.alignment),
                                              options.alignment))
               .first;
    }
    return it->second;
  };

  RelationScanCheckResult result;
  result.reference_is_odometry = has_odometry ? 0 : -1;
  double sum_fitted = 0.0, sum_fitted_error = 0.0, sum_error = 0.0;
  double sum_reference = 0.0, sum_trajectory = 0.0, error_reference_better = 0.0,
         error_trajectory_better = 0.0;
  for (const Relation& r : relations) {
    if (std::abs(r.t2 - r.t1) > options.max_gap_s) {
      ++result.beyond_gap;
      continue;
    }
    const long scan_a = scans_by_time.Find(r.t1, options.time_tolerance_s);
    const long scan_b = scans_by_time.Find(r.t2, options.time_tolerance_s);
    const long pose_a = poses_by_time.Find(r.t1, options.time_tolerance_s);
    const long pose_b = poses_by_time.Find(r.t2, options.time_tolerance_s);
    if (scan_a < 0 || scan_b < 0 || pose_a < 0 || pose_b < 0) {
      ++result.without_scan;
      continue;
    }
    const Pose2 estimated = poses[pose_a].pose.inverse() * poses[pose_b].pose;
    const AlignmentTarget& a = target_of(scan_a);
    const ScanPoints& b = target_of(scan_b).points();
    const ScanAlignment by_reference = a.Residual(b, r.t1_from_t2);
    const ScanAlignment by_trajectory = a.Residual(b, estimated);
    if (!by_reference.Valid(options.alignment) || !by_trajectory.Valid(options.alignment)) {
      ++result.too_few_pairs;
      continue;
    }
    ++result.checked;
    sum_reference += by_reference.trimmed_mean_m;
    sum_trajectory += by_trajectory.trimmed_mean_m;
    const double translation_error = (r.t1_from_t2.inverse() * estimated).translation().norm();
    const Pose2 fitted = a.Fit(b, estimated);
    sum_fitted += a.Residual(b, fitted).trimmed_mean_m;
    sum_fitted_error += (r.t1_from_t2.inverse() * fitted).translation().norm();
    sum_error += translation_error;
    if (by_trajectory.trimmed_mean_m < by_reference.trimmed_mean_m) {
      ++result.trajectory_fits_better;
      error_trajectory_better += translation_error;
    } else {
      error_reference_better += translation_error;
    }
    if (has_odometry) {
      const auto& odometry = *dataset.scan_odometry;
      const Pose2 by_odometry = odometry[scan_a].odom_from_base.inverse() * odometry[scan_b].odom_from_base;
      if ((by_odometry.translation() - r.t1_from_t2.translation()).norm() <= options.odometry_equal_m) {
        ++result.reference_is_odometry;
      }
    }
  }
  if (result.checked == 0) {
    throw InputError({poses_file, 0, ""},
                     "no relation could be checked against the scans (" + std::to_string(result.beyond_gap) +
                         " farther apart than " + std::to_string(options.max_gap_s) + " s, " +
                         std::to_string(result.without_scan) + " without a scan or pose, " +
                         std::to_string(result.too_few_pairs) + " barely overlapping)");
  }
  result.reference_residual_mean_m = sum_reference / result.checked;
  result.trajectory_residual_mean_m = sum_trajectory / result.checked;
  result.fitted_residual_mean_m = sum_fitted / result.checked;
  result.fitted_error_mean_m = sum_fitted_error / result.checked;
  result.trajectory_error_mean_m = sum_error / result.checked;
  const int reference_better = result.checked - result.trajectory_fits_better;
  if (reference_better > 0)
    result.error_where_reference_fits_better_m = error_reference_better / reference_better;
  if (result.trajectory_fits_better > 0) {
    result.error_where_trajectory_fits_better_m = error_trajectory_better / result.trajectory_fits_better;
  }
  return result;
}

std::string RelationScanCheckResult::ToJson() const {
  char buffer[640];
  std::snprintf(
      buffer, sizeof(buffer),
      "{\"checked\": %d, \"beyond_gap\": %d, \"without_scan\": %d, \"too_few_pairs\": %d, "
      "\"residual_m\": {\"reference\": %.6f, \"trajectory\": %.6f, \"fitted\": %.6f}, "
      "\"trajectory_fits_better\": %d, \"reference_is_odometry\": %d, "
      "\"error_m\": {\"trajectory\": %.6f, \"fitted\": %.6f, \"where_reference_fits_better\": %.6f, "
      "\"where_trajectory_fits_better\": %.6f}}",
      checked, beyond_gap, without_scan, too_few_pairs, reference_residual_mean_m, trajectory_residual_mean_m,
      fitted_residual_mean_m, trajectory_fits_better, reference_is_odometry, trajectory_error_mean_m,
      fitted_error_mean_m, error_where_reference_fits_better_m, error_where_trajectory_fits_better_m);
  return buffer;
}

}  // namespace twintag::evaluation
