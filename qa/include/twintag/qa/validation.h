#pragma once
// QA checks of a map and a tag database against each other (and, with a
// recording, against its images): what `twintag validate` runs after every
// re-commissioning. Each check is named, carries its numbers and passes or
// fails; a report passes only when every check that ran passed.

#include <optional>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/enum_names.h"
#include "twintag/common/trajectory.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/survey.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::qa {

struct ValidationOptions {
  // A tag is glued to something the LiDAR sees: its centre (in 2D) within
  // this of an occupied cell.
  double max_wall_distance_m = 0.10;
  // In front of the tag, along its normal, this far is free space.
  double free_probe_m = 0.30;
  // Tags face sideways (walls, machines): the normal's tilt off horizontal.
  double max_normal_tilt_deg = 20.0;
  // Pair baseline and coplanarity (the survey's pair rules).
  tagdb::PairOptions pairs;
  // 1-sigma limits from the database's covariances (largest axis).
  double max_position_sigma_m = 0.01;
  double max_rotation_sigma_deg = 2.0;
  // Per-tag corner reprojection RMS: as stored, and re-measured on a dataset.
  double max_reprojection_rms_px = 1.5;
  tagdb::DetectorOptions detector;
  int threads = 0;  // Detection threads with a dataset; 0 = all cores.
  bool progress = false;

  std::string Check() const;  // Empty if valid, else the reason.
};

// Reads a YAML file of ValidationOptions keys (flat: max_wall_distance_m, ...,
// pair_min_distance_m, pair_max_distance_m, pair_max_angle_deg,
// pair_max_offset_m); unknown keys are errors with their line.
ValidationOptions ReadValidationOptions(const std::string& path);

enum class CheckStatus { kPass, kFail, kSkipped };
inline constexpr EnumName<CheckStatus> kCheckStatusNames[] = {
    {CheckStatus::kPass, "pass"},
    {CheckStatus::kFail, "FAIL"},
    {CheckStatus::kSkipped, "skipped"},
};
inline const char* CheckStatusName(CheckStatus status) { return NameOf(kCheckStatusNames, status); }

struct CheckResult {
  std::string name;
  CheckStatus status = CheckStatus::kPass;
  std::string summary;                // One line with the numbers.
  std::vector<std::string> problems;  // One per failing item (tag or pair).
  std::optional<double> worst;        // The worst value over items, in `unit`.
  std::optional<double> limit;
  std::string unit;
};

struct ValidationReport {
  std::vector<CheckResult> checks;
  std::vector<std::string> warnings;  // Not failures (an unseen tag, an unknown id).
  bool AllPassed() const;
  int Failed() const;
};

// The checks that need only the map and the database: schema, tags_on_boundary,
// tags_face_free_space, pairs, covariances, stored_reprojection.
ValidationReport ValidateMapAndTags(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                                    const ValidationOptions& options);

// The dataset check: every image's detections of database tags reprojected
// from the database through map_from_base (interpolated in `trajectory`) and
// the camera; per-tag RMS against the limit. Throws InputError for a dataset
// without a camera or a trajectory that covers none of its images.
CheckResult CheckDatasetReprojection(const Dataset& dataset, const std::vector<TimedPose3>& trajectory,
                                     const tagdb::TagDatabase& database, const ValidationOptions& options,
                                     std::vector<std::string>* warnings);

// A report as JSON (checks with status, numbers and problems).
std::string ValidationReportJson(const ValidationReport& report);

}  // namespace twintag::qa
