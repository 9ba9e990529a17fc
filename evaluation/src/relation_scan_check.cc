#include "twintag/evaluation/relation_scan_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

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

namespace {

// Index of the entry at time t within the tolerance, or -1; `sorted` holds (t, index).
long FindTime(const std::vector<std::pair<double, size_t>>& sorted, double t, double tolerance) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(t - tolerance, size_t{0}));
  if (it == sorted.end() || it->first > t + tolerance) return -1;
  return static_cast<long>(it->second);
}

template <typename T, typename TimeOf>
std::vector<std::pair<double, size_t>> ByTime(const std::vector<T>& items, TimeOf time_of) {
  std::vector<std::pair<double, size_t>> sorted;
  sorted.reserve(items.size());
  for (size_t i = 0; i < items.size(); ++i) sorted.emplace_back(time_of(items[i]), i);
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

}  // namespace

RelationScanCheckResult CheckRelationsAgainstScans(const Dataset& dataset,
                                                   const std::vector<TimedPose2>& poses,
                                                   const std::vector<Relation>& relations,
                                                   const RelationScanCheckOptions& options,
                                                   const std::string& poses_file) {
  const std::string error = options.Check();
  if (!error.empty()) throw InputError({poses_file, 0, ""}, "relation scan check: " + error);
  const auto scans_by_time = ByTime(dataset.scans, [](const Scan& s) { return s.t; });
  const auto poses_by_time = ByTime(poses, [](const TimedPose2& p) { return p.t; });
  const bool has_odometry = dataset.scan_odometry.has_value();

  std::map<long, ScanPoints> points;  // Per scan index, made once.
  const auto points_of = [&](long scan) -> const ScanPoints& {
    auto it = points.find(scan);
    if (it == points.end()) {
      it = points.emplace(scan, ScanPointsInBase(dataset.scans[scan], dataset.info.laser, options.alignment))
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
    const long scan_a = FindTime(scans_by_time, r.t1, options.time_tolerance_s);
    const long scan_b = FindTime(scans_by_time, r.t2, options.time_tolerance_s);
    const long pose_a = FindTime(poses_by_time, r.t1, options.time_tolerance_s);
    const long pose_b = FindTime(poses_by_time, r.t2, options.time_tolerance_s);
    if (scan_a < 0 || scan_b < 0 || pose_a < 0 || pose_b < 0) {
      ++result.without_scan;
      continue;
    }
    const Pose2 estimated = poses[pose_a].pose.inverse() * poses[pose_b].pose;
    const ScanAlignment by_reference =
        AlignmentResidual(points_of(scan_a), points_of(scan_b), r.t1_from_t2, options.alignment);
    const ScanAlignment by_trajectory =
        AlignmentResidual(points_of(scan_a), points_of(scan_b), estimated, options.alignment);
    if (!by_reference.Valid(options.alignment) || !by_trajectory.Valid(options.alignment)) {
      ++result.too_few_pairs;
      continue;
    }
    ++result.checked;
    sum_reference += by_reference.trimmed_mean_m;
    sum_trajectory += by_trajectory.trimmed_mean_m;
    const double translation_error = (r.t1_from_t2.inverse() * estimated).translation().norm();
    const Pose2 fitted = FitAlignment(points_of(scan_a), points_of(scan_b), estimated, options.alignment);
    sum_fitted +=
        AlignmentResidual(points_of(scan_a), points_of(scan_b), fitted, options.alignment).trimmed_mean_m;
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
