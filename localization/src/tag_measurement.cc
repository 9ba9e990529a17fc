#include "twintag/localization/tag_measurement.h"

#include "twintag/tagdb/tag_pose.h"

namespace twintag::localization {

std::vector<TagObservation> MeasureTags(const std::vector<tagdb::TagDetection>& detections,
                                        const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                                        const tagdb::TagDatabase& database, double default_size_m,
                                        const TagMeasurementModel& model) {
  std::vector<TagObservation> out;
  const double focal = 0.5 * (camera.fx + camera.fy);
  for (const tagdb::TagDetection& d : detections) {
    const tagdb::TagRecord* record = database.Find(d.id);
    const double size = record ? record->size_m : default_size_m;
    const std::vector<tagdb::CameraFromTagCandidate> candidates =
        tagdb::EstimateCameraFromTag(d.corners_px, camera, size);
    if (candidates.empty()) continue;
    // The two IPPE solutions share the position; only their tilt differs.
    const tagdb::CameraFromTagCandidate& best = candidates.front();
    TagObservation o;
    o.id = d.id;
    o.base_from_tag = base_from_camera * best.camera_from_tag;
    o.camera_in_base = base_from_camera.translation();
    o.distance_m = best.camera_from_tag.translation().norm();
    const Eigen::Matrix3d r = base_from_camera.linear();
    o.position_covariance =
        r * model.PositionCovarianceInCamera(best.camera_from_tag.translation(), focal, size) * r.transpose();
    o.rotation_sigma_rad = model.RotationSigma(o.distance_m, focal, size);
    o.reprojection_rms_px = best.reprojection_rms_px;
    out.push_back(o);
  }
  return out;
}

}  // namespace twintag::localization
