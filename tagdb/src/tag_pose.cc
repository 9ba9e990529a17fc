#include "twintag/tagdb/tag_pose.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {

std::vector<CameraFromTagCandidate> EstimateCameraFromTag(const std::array<Eigen::Vector2d, 4>& corners_px,
                                                          const CameraModel& camera, double size_m) {
  std::vector<CameraFromTagCandidate> out;
  if (!(size_m > 0.0)) return out;
  const std::array<Eigen::Vector3d, 4> corners_in_tag = TagCornersInTag(size_m);
  // IPPE_SQUARE wants (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2):
  // the detector's left-top, right-top, right-bottom, left-bottom.
  constexpr std::array<int, 4> kIppeOrder = {3, 2, 1, 0};
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> normalised;
  for (int k : kIppeOrder) {
    const std::optional<Eigen::Vector3d> ray = camera.Unproject(corners_px[k]);
    if (!ray) return out;
    object.emplace_back(corners_in_tag[k].x(), corners_in_tag[k].y(), 0.0);
    normalised.emplace_back(ray->x(), ray->y());
  }
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvecs, tvecs, false,
                        cv::SOLVEPNP_IPPE_SQUARE);
  } catch (const cv::Exception&) {
    return out;
  }
  for (size_t i = 0; i < rvecs.size(); ++i) {
    cv::Mat rotation;
    cv::Rodrigues(rvecs[i], rotation);
    CameraFromTagCandidate candidate;
    Eigen::Matrix3d r;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r(a, b) = rotation.at<double>(a, b);
    }
    candidate.camera_from_tag.linear() = r;
    candidate.camera_from_tag.translation() =
        Eigen::Vector3d(tvecs[i].at<double>(0), tvecs[i].at<double>(1), tvecs[i].at<double>(2));
    double sum_sq = 0.0;
    bool visible = true;
    for (int k = 0; k < 4; ++k) {
      const std::optional<Eigen::Vector2d> pixel =
          camera.Project(candidate.camera_from_tag * corners_in_tag[k]);
      if (!pixel) {
        visible = false;
        break;
      }
      sum_sq += (*pixel - corners_px[k]).squaredNorm();
    }
    if (!visible) continue;
    candidate.reprojection_rms_px = std::sqrt(sum_sq / 4.0);
    out.push_back(candidate);
  }
  std::sort(out.begin(), out.end(), [](const CameraFromTagCandidate& a, const CameraFromTagCandidate& b) {
    return a.reprojection_rms_px < b.reprojection_rms_px;
  });
  return out;
}

}  // namespace twintag::tagdb
