// The only file of tagdb that includes Ceres.
#include "twintag/tagdb/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {

std::string BundleAdjustmentOptions::Check() const {
  if (!(huber_px > 0.0)) return "huber_px must be > 0";
  if (!(outlier_rms_px > 0.0) || !(outlier_factor >= 1.0))
    return "outlier thresholds must be > 0 (factor >= 1)";
  if (max_rounds < 1 || max_iterations < 1) return "max_rounds and max_iterations must be >= 1";
  return "";
}

const char* BundleStatusName(BundleStatus status) {
  switch (status) {
    case BundleStatus::kOk:
      return "ok";
    case BundleStatus::kNoObservations:
      return "no_observations";
    case BundleStatus::kSolverFailed:
      return "solver_failed";
  }
  return "?";
}

namespace {

// Reprojection of a detection's four corners. Parameter: delta (6) =
// (translation added in the map frame, rotation vector on the left) around
// the fixed map_from_tag; so the covariance of delta is the database's.
class CornerReprojectionCost {
 public:
  CornerReprojectionCost(const CornerObservation& o, const Eigen::Isometry3d& map_from_tag, double size_m,
                         const CameraModel& camera)
      : camera_(camera), observed_(o.corners_px) {
    const Eigen::Isometry3d camera_from_map = o.map_from_camera.inverse();
    camera_from_map_r_ = camera_from_map.linear();
    camera_from_map_t_ = camera_from_map.translation();
    const std::array<Eigen::Vector3d, 4> in_tag = TagCornersInTag(size_m);
    for (int k = 0; k < 4; ++k) {
      // Corner offset from the tag origin, in the map frame, and the origin.
      corner_offset_in_map_[k] = map_from_tag.linear() * in_tag[k];
    }
    tag_origin_in_map_ = map_from_tag.translation();
  }

  template <typename T>
  bool operator()(const T* const delta, T* residuals) const {
    for (int k = 0; k < 4; ++k) {
      const T offset[3] = {T(corner_offset_in_map_[k].x()), T(corner_offset_in_map_[k].y()),
                           T(corner_offset_in_map_[k].z())};
      T rotated[3];
      ceres::AngleAxisRotatePoint(delta + 3, offset, rotated);
      T p_map[3];
      for (int i = 0; i < 3; ++i) p_map[i] = rotated[i] + T(tag_origin_in_map_[i]) + delta[i];
      T p_cam[3];
      for (int i = 0; i < 3; ++i) {
        p_cam[i] = T(camera_from_map_t_[i]);
        for (int j = 0; j < 3; ++j) p_cam[i] += T(camera_from_map_r_(i, j)) * p_map[j];
      }
      if (p_cam[2] <= T(1e-6)) return false;  // Behind the camera: reject this step.
      const T x = p_cam[0] / p_cam[2], y = p_cam[1] / p_cam[2];
      const T r2 = x * x + y * y;
      const auto& d = camera_.distortion;  // k1, k2, p1, p2, k3
      const T radial = T(1.0) + T(d[0]) * r2 + T(d[1]) * r2 * r2 + T(d[4]) * r2 * r2 * r2;
      const T xd = x * radial + T(2.0 * d[2]) * x * y + T(d[3]) * (r2 + T(2.0) * x * x);
      const T yd = y * radial + T(d[2]) * (r2 + T(2.0) * y * y) + T(2.0 * d[3]) * x * y;
      residuals[2 * k] = T(camera_.fx) * xd + T(camera_.cx) - T(observed_[k].x());
      residuals[2 * k + 1] = T(camera_.fy) * yd + T(camera_.cy) - T(observed_[k].y());
    }
    return true;
  }

  static ceres::CostFunction* Create(const CornerObservation& o, const Eigen::Isometry3d& map_from_tag,
                                     double size_m, const CameraModel& camera) {
    return new ceres::AutoDiffCostFunction<CornerReprojectionCost, 8, 6>(
        new CornerReprojectionCost(o, map_from_tag, size_m, camera));
  }

 private:
  CameraModel camera_;
  std::array<Eigen::Vector2d, 4> observed_;
  Eigen::Matrix3d camera_from_map_r_;
  Eigen::Vector3d camera_from_map_t_;
  std::array<Eigen::Vector3d, 4> corner_offset_in_map_;
  Eigen::Vector3d tag_origin_in_map_;
};

Eigen::Isometry3d Apply(const Eigen::Isometry3d& map_from_tag, const double* delta) {
  Eigen::Isometry3d out = map_from_tag;
  const Eigen::Vector3d w(delta[3], delta[4], delta[5]);
  if (w.norm() > 0.0)
    out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).matrix() * map_from_tag.linear();
  out.translation() = map_from_tag.translation() + Eigen::Vector3d(delta[0], delta[1], delta[2]);
  return out;
}

double DetectionRms(const CornerObservation& o, const Eigen::Isometry3d& map_from_tag, double size_m,
                    const CameraModel& camera) {
  const std::array<Eigen::Vector3d, 4> in_tag = TagCornersInTag(size_m);
  const Eigen::Isometry3d camera_from_tag = o.map_from_camera.inverse() * map_from_tag;
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const std::optional<Eigen::Vector2d> p = camera.Project(camera_from_tag * in_tag[k]);
    if (!p) return 1e9;
    sum += (*p - o.corners_px[k]).squaredNorm();
  }
  return std::sqrt(sum / 4.0);
}

}  // namespace

void* CreateCornerCostForTest(const CornerObservation& observation, const Eigen::Isometry3d& map_from_tag,
                              double size_m, const CameraModel& camera) {
  return CornerReprojectionCost::Create(observation, map_from_tag, size_m, camera);
}

BundleAdjustmentSummary AdjustTags(const std::vector<CornerObservation>& observations,
                                   const std::map<int, Eigen::Isometry3d>& initial_map_from_tag,
                                   const std::map<int, double>& size_m, const CameraModel& camera,
                                   const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  summary.rejected.assign(observations.size(), false);
  // With the cameras known, tags are independent: one small problem per tag
  // (6 unknowns) is exact and scales linearly with the number of tags.
  std::map<int, std::vector<size_t>> by_tag;
  for (size_t i = 0; i < observations.size(); ++i) {
    const int id = observations[i].tag_id;
    if (initial_map_from_tag.count(id) && size_m.count(id)) by_tag[id].push_back(i);
  }
  if (by_tag.empty()) {
    summary.message = "no detection of a tag with an initial pose";
    return summary;
  }
  double sum_sq = 0.0;
  int corners = 0;
  for (const auto& entry : by_tag) {
    // Named copies, not structured bindings: lambdas below capture them
    // (C++17 does not allow capturing a binding; clang rejects it).
    const int id = entry.first;
    const std::vector<size_t>& indices = entry.second;
    const double size = size_m.at(id);
    Eigen::Isometry3d pose = initial_map_from_tag.at(id);
    const auto build = [&](ceres::Problem* problem, double* delta, bool robust) {
      for (size_t i : indices) {
        if (summary.rejected[i]) continue;
        problem->AddResidualBlock(CornerReprojectionCost::Create(observations[i], pose, size, camera),
                                  robust ? new ceres::HuberLoss(options.huber_px) : nullptr, delta);
      }
    };
    int rounds = 0;
    for (int round = 0; round < options.max_rounds; ++round) {
      ++rounds;
      std::array<double, 6> delta{0, 0, 0, 0, 0, 0};
      ceres::Problem problem;
      build(&problem, delta.data(), true);
      ceres::Solver::Options solver;
      solver.linear_solver_type = ceres::DENSE_QR;
      solver.max_num_iterations = options.max_iterations;
      solver.num_threads = 1;
      solver.logging_type = ceres::SILENT;
      ceres::Solver::Summary ceres_summary;
      ceres::Solve(solver, &problem, &ceres_summary);
      if (!ceres_summary.IsSolutionUsable()) {
        summary.status = BundleStatus::kSolverFailed;
        summary.message = "tag " + std::to_string(id) + ": " + ceres_summary.BriefReport();
        return summary;
      }
      pose = Apply(pose, delta.data());
      // Reject what the solution cannot explain, then solve again.
      std::vector<double> rms;
      for (size_t i : indices) {
        if (!summary.rejected[i]) rms.push_back(DetectionRms(observations[i], pose, size, camera));
      }
      std::vector<double> sorted = rms;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double limit =
          std::max(options.outlier_rms_px, options.outlier_factor * sorted[sorted.size() / 2]);
      bool changed = false;
      size_t k = 0;
      for (size_t i : indices) {
        if (summary.rejected[i]) continue;
        if (rms[k++] > limit && rms.size() > 1) {
          summary.rejected[i] = true;
          changed = true;
        }
      }
      if (!changed) break;
    }
    summary.rounds = std::max(summary.rounds, rounds);
    TagEstimate e;
    e.id = id;
    e.size_m = size;
    e.map_from_tag = pose;
    double tag_sum_sq = 0.0;
    for (size_t i : indices) {
      if (summary.rejected[i]) {
        ++e.detections_rejected;
        continue;
      }
      const double r = DetectionRms(observations[i], pose, size, camera);
      tag_sum_sq += 4.0 * r * r;
      ++e.detections_used;
    }
    e.rms_px = e.detections_used > 0 ? std::sqrt(tag_sum_sq / (4.0 * e.detections_used)) : 0.0;
    sum_sq += tag_sum_sq;
    corners += 4 * e.detections_used;
    summary.detections_used += e.detections_used;
    summary.detections_rejected += e.detections_rejected;
    if (options.compute_covariance && e.detections_used > 0) {
      std::array<double, 6> zero{0, 0, 0, 0, 0, 0};
      ceres::Problem problem;
      build(&problem, zero.data(), false);
      ceres::Covariance::Options covariance_options;
      covariance_options.num_threads = 1;
      ceres::Covariance covariance(covariance_options);
      const std::vector<std::pair<const double*, const double*>> blocks = {{zero.data(), zero.data()}};
      if (covariance.Compute(blocks, &problem)) {
        double c[36];
        covariance.GetCovarianceBlock(zero.data(), zero.data(), c);
        // Unit-weight residuals: scale by the corner noise actually seen
        // (the a-posteriori variance factor, floored at 0.1 px so a perfect
        // fit does not claim a perfect tag).
        const double sigma2 = std::pow(std::max(0.1, e.rms_px), 2);
        for (int r = 0; r < 6; ++r) {
          for (int q = 0; q < 6; ++q) e.covariance(r, q) = sigma2 * c[6 * r + q];
        }
        e.has_covariance = true;
      }
    }
    summary.tags.push_back(e);
  }
  summary.rms_px = corners > 0 ? std::sqrt(sum_sq / corners) : 0.0;
  summary.status = BundleStatus::kOk;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace twintag::tagdb
