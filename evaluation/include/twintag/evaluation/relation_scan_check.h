#pragma once
// Checks a benchmark's reference relations against the scans they relate:
// for every relation between two scans close enough in time to overlap, how
// well the reference and the estimated trajectory each lay one scan on the
// other (scan_alignment.h). A relation error is only as meaningful as the
// reference: where the trajectory aligns the scans better than the
// reference does, no better alignment can lower that relation's error.

#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/evaluation/relations.h"
#include "twintag/evaluation/scan_alignment.h"

namespace twintag::evaluation {

struct RelationScanCheckOptions {
  ScanAlignmentOptions alignment;
  double max_gap_s = 1.0;          // Relations between scans farther apart in time are not checked.
  double time_tolerance_s = 1e-5;  // Scans and poses are matched to relation times within this.
  double odometry_equal_m =
      0.0015;  // A reference translation this close to the odometry's is "the odometry's".

  std::string Check() const;  // Empty if valid.
};

struct RelationScanCheckResult {
  int checked = 0;                          // Relations whose two scans both alignments could be scored on.
  int beyond_gap = 0;                       // Farther apart than max_gap_s.
  int without_scan = 0;                     // t1 or t2 is no scan's time, or no pose's.
  int too_few_pairs = 0;                    // The scans barely overlap at one of the two poses.
  double reference_residual_mean_m = 0.0;   // Mean over the checked relations...
  double trajectory_residual_mean_m = 0.0;  // ...of the trimmed point-to-line residual.
  int trajectory_fits_better = 0;           // Relations where the trajectory's residual is the smaller.
  // The two scans fitted to each other (AlignmentTarget::Fit, from the trajectory's
  // relation): their residual, and that fit's relation error against the
  // reference beside the trajectory's (translation, m, mean over the checked).
  double fitted_residual_mean_m = 0.0;
  double fitted_error_mean_m = 0.0;
  double trajectory_error_mean_m = 0.0;
  // Checked relations whose reference translation is the dataset's scan
  // odometry's (-1: the dataset has none).
  int reference_is_odometry = -1;
  // The trajectory's relation error (translation, m) on the checked
  // relations, split by which of the two aligns the scans better.
  double error_where_reference_fits_better_m = 0.0;
  double error_where_trajectory_fits_better_m = 0.0;

  std::string ToJson() const;
};

// Throws InputError (naming `poses_file`) when nothing could be checked.
RelationScanCheckResult CheckRelationsAgainstScans(const Dataset& dataset,
                                                   const std::vector<TimedPose2>& poses,
                                                   const std::vector<Relation>& relations,
                                                   const RelationScanCheckOptions& options,
                                                   const std::string& poses_file = "");

}  // namespace twintag::evaluation
