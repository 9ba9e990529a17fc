#include "twintag/evaluation/tag_layout.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace twintag::evaluation {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

}  // namespace

TagLayoutScore ScoreAgainstLayout(const tagdb::TagDatabase& surveyed,
                                  const std::map<int, Eigen::Isometry3d>& layout_from_tag) {
  TagLayoutScore out;
  out.layout_tags = static_cast<int>(layout_from_tag.size());
  std::vector<int> ids;
  for (const auto& [id, pose] : layout_from_tag) {
    if (surveyed.Find(id)) {
      ids.push_back(id);
    } else {
      out.missing.push_back(id);
    }
  }
  for (const tagdb::TagRecord& t : surveyed.tags) {
    if (layout_from_tag.count(t.id) == 0) out.not_in_layout.push_back(t.id);
  }
  std::sort(out.not_in_layout.begin(), out.not_in_layout.end());
  out.matched = static_cast<int>(ids.size());
  if (out.matched < 3) return out;
  Eigen::Matrix3Xd in_layout(3, out.matched), in_map(3, out.matched);
  for (int k = 0; k < out.matched; ++k) {
    in_layout.col(k) = layout_from_tag.at(ids[k]).translation();
    in_map.col(k) = surveyed.Find(ids[k])->map_from_tag.translation();
  }
  out.map_from_layout.matrix() = Eigen::umeyama(in_layout, in_map, false);
  const Eigen::Matrix4d similarity = Eigen::umeyama(in_layout, in_map, true);
  out.scale = similarity.topLeftCorner<3, 3>().determinant() > 0.0
                  ? std::cbrt(similarity.topLeftCorner<3, 3>().determinant())
                  : 0.0;
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero(), layout_normal_sum = Eigen::Vector3d::Zero();
  double sum_sq = 0.0, scaled_sum_sq = 0.0, normal_sum_sq = 0.0;
  for (int k = 0; k < out.matched; ++k) {
    const tagdb::TagRecord& t = *surveyed.Find(ids[k]);
    const Eigen::Isometry3d& expected = layout_from_tag.at(ids[k]);
    TagLayoutError e;
    e.id = ids[k];
    e.centre_m = (out.map_from_layout * expected.translation() - in_map.col(k)).norm();
    const Eigen::Vector3d normal = t.map_from_tag.linear().col(2);
    const Eigen::Vector3d expected_normal = out.map_from_layout.linear() * expected.linear().col(2);
    e.normal_deg = AngleDeg(normal, expected_normal);
    normal_sum += normal;
    layout_normal_sum += expected_normal;
    sum_sq += e.centre_m * e.centre_m;
    const double scaled = (similarity.topLeftCorner<3, 3>() * in_layout.col(k) +
                           similarity.topRightCorner<3, 1>() - in_map.col(k))
                              .norm();
    scaled_sum_sq += scaled * scaled;
    normal_sum_sq += e.normal_deg * e.normal_deg;
    if (e.centre_m > out.centre_max_m) {
      out.centre_max_m = e.centre_m;
      out.worst_tag = e.id;
    }
    out.normal_max_deg = std::max(out.normal_max_deg, e.normal_deg);
    out.tags.push_back(e);
  }
  out.centre_rms_m = std::sqrt(sum_sq / out.matched);
  out.centre_rms_scaled_m = std::sqrt(scaled_sum_sq / out.matched);
  out.normal_rms_deg = std::sqrt(normal_sum_sq / out.matched);
  out.board_normal_deg = AngleDeg(normal_sum, layout_normal_sum);
  out.status = TagLayoutStatus::kScored;
  return out;
}

}  // namespace twintag::evaluation
