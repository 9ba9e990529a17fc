#pragma once
// Robot pose from AprilTags with known map poses.
//  - Single tag (the paper's eq. 15): map_from_tag * tag_from_camera *
//    camera_from_base. Uses the tag's measured rotation, whose error is
//    multiplied by the distance: a baseline only.
//  - Dual tag (the paper's eqs. 5-12): only the two tags' *positions* in
//    base_link and in the map; the yaw is the angle between the two
//    baselines, the translation aligns their midpoints. Closed form.
//  - Multi tag: a weighted 2D rigid fit over three or more tags (Gauss-Newton
//    from the closed-form Procrustes solution) with iterative rejection of the
//    tag whose residual is largest in its own sigma.
// Every result has a 3x3 covariance over (x, y, yaw) propagated from the
// observations' covariances (tag_measurement.h) and from the database's tag
// covariances.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "twintag/common/enum_names.h"
#include "twintag/common/pose2.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {

// One tag measured in the robot frame.
struct TagObservation {
  int id = 0;
  Eigen::Isometry3d base_from_tag = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Identity();  // Of base_from_tag's translation.
  Eigen::Vector3d camera_in_base = Eigen::Vector3d::Zero();
  double distance_m = 0.0;          // Camera to tag centre.
  double rotation_sigma_rad = 0.0;  // Of the measured tag rotation (single-tag baseline only).
  double reprojection_rms_px = 0.0;
};

struct TagFixOptions {
  double min_baseline_m = 0.15;        // Tags closer together than this are rejected.
  double baseline_tolerance_m = 0.10;  // |measured - surveyed| baseline, plus 4 sigma.
  double min_view_angle_deg = 15.0;    // Baseline vs the ray to its midpoint; below = ambiguous.
  double outlier_sigma = 4.0;          // Multi-tag residual rejection, in sigmas...
  double outlier_min_m = 0.05;         // ...and never below this many metres.
  std::string Check() const;
};

enum class TagFixStatus { kOk, kAmbiguous, kTooFewTags, kRejected };
inline constexpr EnumName<TagFixStatus> kTagFixStatusNames[] = {
    {TagFixStatus::kOk, "ok"},
    {TagFixStatus::kAmbiguous, "ambiguous"},
    {TagFixStatus::kTooFewTags, "too_few_tags"},
    {TagFixStatus::kRejected, "rejected"},
};
inline const char* TagFixStatusName(TagFixStatus status) { return NameOf(kTagFixStatusNames, status); }

enum class TagFixMethod { kNone, kSingle, kDual, kMulti };
inline constexpr EnumName<TagFixMethod> kTagFixMethodNames[] = {
    {TagFixMethod::kNone, "none"},
    {TagFixMethod::kSingle, "single"},
    {TagFixMethod::kDual, "dual"},
    {TagFixMethod::kMulti, "multi"},
};
inline const char* TagFixMethodName(TagFixMethod method) { return NameOf(kTagFixMethodNames, method); }

struct TagFix {
  TagFixStatus status = TagFixStatus::kTooFewTags;
  TagFixMethod method = TagFixMethod::kNone;
  std::string reason;  // Why it is not ok, in words.
  Pose2 map_from_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  std::vector<int> tags_used;
  std::vector<int> tags_rejected;  // Outliers or ids missing from the database.
  bool ok() const { return status == TagFixStatus::kOk; }
};

TagFix SingleTagFix(const TagObservation& observation, const tagdb::TagDatabase& database);
TagFix DualTagFix(const TagObservation& a, const TagObservation& b, const tagdb::TagDatabase& database,
                  const TagFixOptions& options);
TagFix MultiTagFix(const std::vector<TagObservation>& observations, const tagdb::TagDatabase& database,
                   const TagFixOptions& options);
// Dual with two known tags, multi with more; single-tag sightings are not a fix.
TagFix BestTagFix(const std::vector<TagObservation>& observations, const tagdb::TagDatabase& database,
                  const TagFixOptions& options);

}  // namespace twintag::localization
