#include "twintag/localization/tag_measurement.h"

#include <algorithm>
#include <cmath>

#include "twintag/tagdb/tag_pose.h"

namespace twintag::localization {
namespace {

constexpr double kReferenceSidePx = 32.0;

std::string CheckNoise(const char* name, const CornerMethodNoise& noise) {
  for (const PixelNoise* n : {&noise.centre, &noise.size}) {
    if (!(n->base_px >= 0.0) || !(n->at_32px >= 0.0) || !(n->smear_gain >= 0.0) ||
        !(n->base_px + n->at_32px > 0.0))
      return std::string(name) + ": pixel noise must be >= 0 and not all zero";
  }
  return "";
}

}  // namespace

double PixelNoise::At(double side_px, double smear_px) const {
  const double side = std::max(side_px, 1.0);
  return std::hypot(base_px, at_32px * kReferenceSidePx / side, smear_gain * smear_px * smear_px / side);
}

const CornerMethodNoise& TagMeasurementModel::For(tagdb::CornerMethod method) const {
  switch (method) {
    case tagdb::CornerMethod::kEdges:
      return edges;
    case tagdb::CornerMethod::kTemplate:
      return template_fit;
    case tagdb::CornerMethod::kLibrary:
      break;
  }
  return library;
}

Eigen::Matrix3d TagMeasurementModel::PositionCovarianceInCamera(const Eigen::Vector3d& tag_in_camera,
                                                                double focal_px, double side_px,
                                                                double smear_px,
                                                                tagdb::CornerMethod method) const {
  const CornerMethodNoise& noise = For(method);
  const double d = tag_in_camera.norm();
  const Eigen::Vector3d u = tag_in_camera / std::max(d, 1e-9);
  const double side = std::max(side_px, 1.0);
  const double lateral =
      std::max(min_position_sigma_m, noise_scale * d * noise.centre.At(side, smear_px) / focal_px);
  const double depth = std::max(min_position_sigma_m, noise_scale * d * noise.size.At(side, smear_px) / side);
  const Eigen::Matrix3d along = u * u.transpose();
  return lateral * lateral * (Eigen::Matrix3d::Identity() - along) + depth * depth * along;
}

double TagMeasurementModel::SmearPx(double focal_px, double yaw_rate_radps) const {
  return focal_px * std::abs(yaw_rate_radps) * exposure_s;
}

double TagMeasurementModel::RotationSigma(double distance_m, double focal_px, double size_m) const {
  return 2.0 * rotation_corner_sigma_px * distance_m / (focal_px * size_m);
}

std::string TagMeasurementModel::Check() const {
  for (const auto& [name, noise] : {std::pair<const char*, const CornerMethodNoise*>{"edges", &edges},
                                    {"template_fit", &template_fit},
                                    {"library", &library}}) {
    if (std::string error = CheckNoise(name, *noise); !error.empty()) return error;
  }
  if (!(exposure_s >= 0.0)) return "exposure_s must be >= 0";
  if (!(noise_scale > 0.0)) return "noise_scale must be > 0";
  if (!(min_position_sigma_m >= 0.0)) return "min_position_sigma_m must be >= 0";
  if (!(rotation_corner_sigma_px > 0.0)) return "rotation_corner_sigma_px must be > 0";
  return "";
}

double TagSidePx(const std::array<Eigen::Vector2d, 4>& corners_px) {
  double twice_area = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = corners_px[i];
    const Eigen::Vector2d& b = corners_px[(i + 1) % 4];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  return std::sqrt(0.5 * std::abs(twice_area));
}

std::vector<TagObservation> MeasureTags(const std::vector<tagdb::TagDetection>& detections,
                                        const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                                        const tagdb::TagDatabase& database, double default_size_m,
                                        const TagMeasurementModel& model, double yaw_rate_radps) {
  std::vector<TagObservation> out;
  const double focal = 0.5 * (camera.fx + camera.fy);
  const double smear = model.SmearPx(focal, yaw_rate_radps);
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
        r *
        model.PositionCovarianceInCamera(best.camera_from_tag.translation(), focal, TagSidePx(d.corners_px),
                                         smear, d.corner_method) *
        r.transpose();
    o.rotation_sigma_rad = model.RotationSigma(o.distance_m, focal, size);
    o.reprojection_rms_px = best.reprojection_rms_px;
    out.push_back(o);
  }
  return out;
}

double YawRateAt(const std::vector<OdomSample>& odometry, double t, double half_window_s) {
  const auto before = [](const OdomSample& s, double value) { return s.t < value; };
  const auto after = [](double value, const OdomSample& s) { return value < s.t; };
  const auto first = std::lower_bound(odometry.begin(), odometry.end(), t - half_window_s, before);
  const auto end = std::upper_bound(first, odometry.end(), t + half_window_s, after);
  if (end - first < 2) return 0.0;
  const OdomSample& last = *(end - 1);
  if (!(last.t > first->t)) return 0.0;
  return NormalizeAngle(last.odom_from_base.yaw - first->odom_from_base.yaw) / (last.t - first->t);
}

}  // namespace twintag::localization
