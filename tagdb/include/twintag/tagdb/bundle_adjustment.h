#pragma once
// Bundle adjustment of surveyed tags (Ceres): unknowns map_from_tag for every
// tag, residuals the reprojection of the four corners of every detection
// through the full camera model (plumb_bob distortion), a Huber loss, and
// rounds that reject detections whose RMS stays above a threshold and
// re-solve. Camera poses are known (the map builder's trajectory).
// Covariances come from ceres::Covariance in the tag database's convention:
// (x, y, z) added in the map frame, (rx, ry, rz) a rotation vector applied on
// the left, map_from_tag_true = Exp(r) * map_from_tag.

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/enum_names.h"
#include "twintag/tagdb/tag_database.h"

namespace ceres {
class CostFunction;
}

namespace twintag::tagdb {

struct CornerObservation {
  int tag_id = 0;
  int image = 0;                              // Index into the dataset's images (for reports).
  std::array<Eigen::Vector2d, 4> corners_px;  // Detector order.
  Eigen::Isometry3d map_from_camera = Eigen::Isometry3d::Identity();
  // The robot pose the camera pose came from (map_from_camera =
  // map_from_base * base_from_camera); used when cameras are refined.
  Eigen::Isometry3d map_from_base = Eigen::Isometry3d::Identity();
};

struct BundleAdjustmentOptions {
  double huber_px = 1.0;
  double outlier_rms_px = 2.0;  // A detection above this after a solve is rejected...
  double outlier_factor = 4.0;  // ...when it is also this many times the median RMS.
  int max_rounds = 3;
  int max_iterations = 100;
  bool compute_covariance = true;
  std::string Check() const;
};

enum class BundleStatus { kOk, kNoObservations, kSolverFailed };
inline constexpr EnumName<BundleStatus> kBundleStatusNames[] = {
    {BundleStatus::kOk, "ok"},
    {BundleStatus::kNoObservations, "no_observations"},
    {BundleStatus::kSolverFailed, "solver_failed"},
};
inline const char* BundleStatusName(BundleStatus status) { return NameOf(kBundleStatusNames, status); }

struct TagEstimate {
  int id = 0;
  double size_m = 0.16;
  Eigen::Isometry3d map_from_tag = Eigen::Isometry3d::Identity();
  bool has_covariance = false;
  Matrix6d covariance = Matrix6d::Zero();
  int detections_used = 0;
  int detections_rejected = 0;
  double rms_px = 0.0;
};

struct BundleAdjustmentSummary {
  BundleStatus status = BundleStatus::kNoObservations;
  std::string message;
  std::vector<TagEstimate> tags;  // Sorted by id.
  std::vector<bool> rejected;     // Per observation.
  int detections_used = 0;
  int detections_rejected = 0;
  double rms_px = 0.0;  // Over the used detections' corners.
  int rounds = 0;
  double seconds = 0.0;
};

struct FaceAdjustmentOptions {
  // Tags of a pair share a planar face (a machine side, a wall): each centre
  // lies on the other's plane within this (1 sigma), and the normals agree
  // within face_parallel_deg. A single small tag's yaw is weakly seen; the
  // pair's 0.2-1 m baseline fixes its face's yaw to a fraction of a degree.
  double face_flatness_m = 0.002;
  double face_parallel_deg = 0.5;
  // The prior is dropped for a face when it raises a tag's corner RMS by more
  // than this factor: the data say the face is not flat.
  double max_rms_increase = 1.2;
  std::string Check() const;
};

enum class FaceStatus { kAdjusted, kDisagrees, kSolverFailed };

struct FaceAdjustmentSummary {
  int faces = 0;           // Connected groups of paired tags.
  int faces_adjusted = 0;  // With the prior kept.
  int faces_disagreeing = 0;
  std::vector<std::string> notes;  // One per face dropped, with its numbers.
};

// Re-solves the tags of each connected group of `pairs` jointly with the
// coplanarity prior, using the detections `summary` kept; replaces their
// poses, covariances (joint marginals) and RMS in `summary->tags`.
FaceAdjustmentSummary AdjustFaces(const std::vector<CornerObservation>& observations,
                                  const std::vector<std::pair<int, int>>& pairs, const CameraModel& camera,
                                  const BundleAdjustmentOptions& bundle, const FaceAdjustmentOptions& options,
                                  BundleAdjustmentSummary* summary);

struct CameraRefinementOptions {
  // Each image's robot pose (x, y, yaw in the base frame), held by a prior
  // from the trajectory it came from.
  bool refine_poses = false;
  double pose_sigma_m = 0.02;
  double pose_sigma_deg = 0.3;
  // The camera mounting (base_from_camera), shared by all images, held by a
  // weak prior: the camera's height and the tags' heights cannot be told
  // apart from a robot on a floor, so the prior keeps the height as mounted.
  bool refine_extrinsics = false;
  double extrinsic_sigma_m = 0.05;
  double extrinsic_sigma_deg = 3.0;
  std::string Check() const;
  bool Any() const { return refine_poses || refine_extrinsics; }
};

struct CameraRefinementSummary {
  bool ran = false;
  std::string message;                                                 // Why it did not run, if it did not.
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();  // Refined (or as given).
  double extrinsic_shift_m = 0.0, extrinsic_rotation_deg = 0.0;
  int images = 0;
  double max_pose_shift_m = 0.0, max_pose_yaw_deg = 0.0;
  double rms_before_px = 0.0, rms_after_px = 0.0;
  std::map<int, Eigen::Isometry3d> map_from_base;  // Refined, by observation image index.
};

// One joint problem over every tag of `summary`, the robot pose of each image
// and/or the mounting, on the detections `summary` kept; replaces the tags'
// poses, RMS and covariances (marginals of the joint problem).
CameraRefinementSummary RefineCameras(const std::vector<CornerObservation>& observations,
                                      const Eigen::Isometry3d& base_from_camera, const CameraModel& camera,
                                      const BundleAdjustmentOptions& bundle,
                                      const CameraRefinementOptions& options,
                                      BundleAdjustmentSummary* summary);

// `initial_map_from_tag` and `size_m` must have an entry for every tag id in
// `observations`; observations of other ids are ignored.
BundleAdjustmentSummary AdjustTags(const std::vector<CornerObservation>& observations,
                                   const std::map<int, Eigen::Isometry3d>& initial_map_from_tag,
                                   const std::map<int, double>& size_m, const CameraModel& camera,
                                   const BundleAdjustmentOptions& options);

// The cost of one detection for tests (gradient check): 8 residuals over a
// 6-vector (translation delta, left rotation vector) around `map_from_tag`.
// The caller owns the returned cost.
ceres::CostFunction* CreateCornerCostForTest(const CornerObservation& observation,
                                             const Eigen::Isometry3d& map_from_tag, double size_m,
                                             const CameraModel& camera);

}  // namespace twintag::tagdb
