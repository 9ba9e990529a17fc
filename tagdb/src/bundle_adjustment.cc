// The only file of tagdb that includes Ceres.
#include "twintag/tagdb/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include "twintag/common/angles.h"
#include "twintag/common/plumb_bob.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {

std::string CameraRefinementOptions::Check() const {
  if (!(pose_sigma_m > 0.0) || !(pose_sigma_deg > 0.0)) return "pose sigmas must be > 0";
  if (!(extrinsic_sigma_m > 0.0) || !(extrinsic_sigma_deg > 0.0)) return "extrinsic sigmas must be > 0";
  return "";
}

std::string FaceAdjustmentOptions::Check() const {
  if (!(face_flatness_m > 0.0)) return "face_flatness_m must be > 0";
  if (!(face_parallel_deg > 0.0)) return "face_parallel_deg must be > 0";
  if (!(max_rms_increase >= 1.0)) return "max_rms_increase must be >= 1";
  return "";
}

std::string BundleAdjustmentOptions::Check() const {
  if (!(huber_px > 0.0)) return "huber_px must be > 0";
  if (!(outlier_rms_px > 0.0) || !(outlier_factor >= 1.0))
    return "outlier thresholds must be > 0 (factor >= 1)";
  if (max_rounds < 1 || max_iterations < 1) return "max_rounds and max_iterations must be >= 1";
  return "";
}

namespace {

constexpr double kBehindCamera = 1e9;  // DetectionRms of a corner behind the camera.

// A tag corner in the map: its offset from the tag origin (map frame) turned
// by the delta's left rotation vector, plus the origin and the delta's shift.
template <typename T>
void CornerInMap(const Eigen::Vector3d& offset_in_map, const Eigen::Vector3d& origin_in_map, const T* delta,
                 T* p_map) {
  const T offset[3] = {T(offset_in_map.x()), T(offset_in_map.y()), T(offset_in_map.z())};
  T rotated[3];
  ceres::AngleAxisRotatePoint(delta + 3, offset, rotated);
  for (int i = 0; i < 3; ++i) p_map[i] = rotated[i] + T(origin_in_map[i]) + delta[i];
}

// Pinhole + plumb_bob projection of a point in front of the camera, minus the
// observed pixel.
template <typename T>
void PlumbBobResidual(const CameraModel& camera, const T* p_cam, const Eigen::Vector2d& observed,
                      T* residual) {
  const T x = p_cam[0] / p_cam[2], y = p_cam[1] / p_cam[2];
  T xd, yd;
  PlumbBobDistort(camera.distortion.data(), x, y, &xd, &yd);
  residual[0] = T(camera.fx) * xd + T(camera.cx) - T(observed.x());
  residual[1] = T(camera.fy) * yd + T(camera.cy) - T(observed.y());
}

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
      T p_map[3];
      CornerInMap(corner_offset_in_map_[k], tag_origin_in_map_, delta, p_map);
      T p_cam[3];
      for (int i = 0; i < 3; ++i) {
        p_cam[i] = T(camera_from_map_t_[i]);
        for (int j = 0; j < 3; ++j) p_cam[i] += T(camera_from_map_r_(i, j)) * p_map[j];
      }
      if (p_cam[2] <= T(1e-6)) return false;  // Behind the camera: reject this step.
      PlumbBobResidual(camera_, p_cam, observed_[k], residuals + 2 * k);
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

// A detection's corners with the robot pose and the mounting as unknowns too.
// Parameters: the tag's delta (6), the image's robot pose delta (dx, dy in the
// base frame, dyaw: map_from_base' = map_from_base * Exp(d)) and the
// mounting's delta (translation, rotation vector: base_from_camera' =
// base_from_camera * Exp(e)).
class CameraCornerCost {
 public:
  CameraCornerCost(const CornerObservation& o, const Eigen::Isometry3d& map_from_tag,
                   const Eigen::Isometry3d& base_from_camera, double size_m, const CameraModel& camera)
      : camera_(camera), observed_(o.corners_px) {
    const Eigen::Isometry3d base_from_map = o.map_from_base.inverse();
    base_from_map_r_ = base_from_map.linear();
    base_from_map_t_ = base_from_map.translation();
    const Eigen::Isometry3d camera_from_base = base_from_camera.inverse();
    camera_from_base_r_ = camera_from_base.linear();
    camera_from_base_t_ = camera_from_base.translation();
    const std::array<Eigen::Vector3d, 4> in_tag = TagCornersInTag(size_m);
    for (int k = 0; k < 4; ++k) corner_offset_in_map_[k] = map_from_tag.linear() * in_tag[k];
    tag_origin_in_map_ = map_from_tag.translation();
  }

  template <typename T>
  bool operator()(const T* const tag, const T* const pose, const T* const mount, T* residuals) const {
    const T cos_yaw = cos(pose[2]), sin_yaw = sin(pose[2]);
    const T minus_w[3] = {-mount[3], -mount[4], -mount[5]};
    for (int k = 0; k < 4; ++k) {
      T p_map[3];
      CornerInMap(corner_offset_in_map_[k], tag_origin_in_map_, tag, p_map);
      T p_base[3];
      for (int i = 0; i < 3; ++i) {
        p_base[i] = T(base_from_map_t_[i]);
        for (int j = 0; j < 3; ++j) p_base[i] += T(base_from_map_r_(i, j)) * p_map[j];
      }
      // Undo the pose correction: Exp(d)^-1 * p.
      const T dx = p_base[0] - pose[0], dy = p_base[1] - pose[1];
      const T corrected[3] = {cos_yaw * dx + sin_yaw * dy, -sin_yaw * dx + cos_yaw * dy, p_base[2]};
      T p_cam0[3];
      for (int i = 0; i < 3; ++i) {
        p_cam0[i] = T(camera_from_base_t_[i]);
        for (int j = 0; j < 3; ++j) p_cam0[i] += T(camera_from_base_r_(i, j)) * corrected[j];
      }
      // Undo the mounting correction: Exp(e)^-1 * p = R(w)^T (p - t).
      const T shifted[3] = {p_cam0[0] - mount[0], p_cam0[1] - mount[1], p_cam0[2] - mount[2]};
      T p_cam[3];
      ceres::AngleAxisRotatePoint(minus_w, shifted, p_cam);
      if (p_cam[2] <= T(1e-6)) return false;
      PlumbBobResidual(camera_, p_cam, observed_[k], residuals + 2 * k);
    }
    return true;
  }

  static ceres::CostFunction* Create(const CornerObservation& o, const Eigen::Isometry3d& map_from_tag,
                                     const Eigen::Isometry3d& base_from_camera, double size_m,
                                     const CameraModel& camera) {
    return new ceres::AutoDiffCostFunction<CameraCornerCost, 8, 6, 3, 6>(
        new CameraCornerCost(o, map_from_tag, base_from_camera, size_m, camera));
  }

 private:
  CameraModel camera_;
  std::array<Eigen::Vector2d, 4> observed_;
  Eigen::Matrix3d base_from_map_r_, camera_from_base_r_;
  Eigen::Vector3d base_from_map_t_, camera_from_base_t_;
  std::array<Eigen::Vector3d, 4> corner_offset_in_map_;
  Eigen::Vector3d tag_origin_in_map_;
};

// A diagonal prior holding a parameter block at zero.
template <int N>
class ZeroPriorCost {
 public:
  explicit ZeroPriorCost(const std::array<double, N>& inverse_sigma) : inverse_sigma_(inverse_sigma) {}
  template <typename T>
  bool operator()(const T* const x, T* residuals) const {
    for (int i = 0; i < N; ++i) residuals[i] = x[i] * T(inverse_sigma_[i]);
    return true;
  }
  static ceres::CostFunction* Create(const std::array<double, N>& inverse_sigma) {
    return new ceres::AutoDiffCostFunction<ZeroPriorCost, N, N>(new ZeroPriorCost(inverse_sigma));
  }

 private:
  std::array<double, N> inverse_sigma_;
};

// Two tags on one planar face: each centre on the other's plane, normals
// parallel. Parameters: the two tags' deltas (as in CornerReprojectionCost).
class FaceCoplanarityCost {
 public:
  FaceCoplanarityCost(const Eigen::Isometry3d& map_from_a, const Eigen::Isometry3d& map_from_b,
                      double sigma_m, double sigma_rad)
      : normal_a_(map_from_a.linear().col(2)),
        normal_b_(map_from_b.linear().col(2)),
        centre_a_(map_from_a.translation()),
        centre_b_(map_from_b.translation()),
        inv_sigma_m_(1.0 / sigma_m),
        inv_sigma_rad_(1.0 / sigma_rad) {}

  template <typename T>
  bool operator()(const T* const delta_a, const T* const delta_b, T* residuals) const {
    const T n0a[3] = {T(normal_a_.x()), T(normal_a_.y()), T(normal_a_.z())};
    const T n0b[3] = {T(normal_b_.x()), T(normal_b_.y()), T(normal_b_.z())};
    T na[3], nb[3];
    ceres::AngleAxisRotatePoint(delta_a + 3, n0a, na);
    ceres::AngleAxisRotatePoint(delta_b + 3, n0b, nb);
    T a_to_b[3];
    for (int i = 0; i < 3; ++i) a_to_b[i] = T(centre_b_[i]) + delta_b[i] - T(centre_a_[i]) - delta_a[i];
    residuals[0] = (na[0] * a_to_b[0] + na[1] * a_to_b[1] + na[2] * a_to_b[2]) * T(inv_sigma_m_);
    residuals[1] = (nb[0] * a_to_b[0] + nb[1] * a_to_b[1] + nb[2] * a_to_b[2]) * T(inv_sigma_m_);
    residuals[2] = (na[1] * nb[2] - na[2] * nb[1]) * T(inv_sigma_rad_);
    residuals[3] = (na[2] * nb[0] - na[0] * nb[2]) * T(inv_sigma_rad_);
    residuals[4] = (na[0] * nb[1] - na[1] * nb[0]) * T(inv_sigma_rad_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Isometry3d& map_from_a, const Eigen::Isometry3d& map_from_b,
                                     double sigma_m, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<FaceCoplanarityCost, 5, 6, 6>(
        new FaceCoplanarityCost(map_from_a, map_from_b, sigma_m, sigma_rad));
  }

 private:
  Eigen::Vector3d normal_a_, normal_b_, centre_a_, centre_b_;
  double inv_sigma_m_, inv_sigma_rad_;
};

// One thread, silent: the problems are small and runs must be reproducible.
ceres::Solver::Options QuietSolver(ceres::LinearSolverType linear_solver, int max_iterations) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = linear_solver;
  solver.max_num_iterations = max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  return solver;
}

// A unit-weight covariance block (row-major 6 x 6) scaled by the corner noise
// actually seen: the a-posteriori variance factor, floored at 0.1 px so a
// perfect fit does not claim a perfect tag.
void StoreCovariance(const double* unit_covariance, TagEstimate* tag) {
  const double sigma2 = std::pow(std::max(0.1, tag->rms_px), 2);
  for (int r = 0; r < 6; ++r) {
    for (int q = 0; q < 6; ++q) tag->covariance(r, q) = sigma2 * unit_covariance[6 * r + q];
  }
  tag->has_covariance = true;
}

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
    if (!p) return kBehindCamera;
    sum += (*p - o.corners_px[k]).squaredNorm();
  }
  return std::sqrt(sum / 4.0);
}

}  // namespace

ceres::CostFunction* CreateCornerCostForTest(const CornerObservation& observation,
                                             const Eigen::Isometry3d& map_from_tag, double size_m,
                                             const CameraModel& camera) {
  return CornerReprojectionCost::Create(observation, map_from_tag, size_m, camera);
}

namespace {

// One tag's adjustment: with the cameras known, tags are independent, so
// one small problem per tag (6 unknowns) is exact and scales linearly.
class TagAdjustment {
 public:
  TagAdjustment(const std::vector<CornerObservation>& observations, const std::vector<size_t>& indices,
                double size, const CameraModel& camera, const BundleAdjustmentOptions& options,
                std::vector<bool>* rejected)
      : observations_(observations),
        indices_(indices),
        size_(size),
        camera_(camera),
        options_(options),
        rejected_(*rejected) {}

  // A detection the start puts behind its camera cannot be evaluated (and is
  // a wrong association or a bad camera pose): rejected up front. Returns
  // how many are left.
  int RejectBehindCamera(const Eigen::Isometry3d& pose) {
    int usable = 0;
    for (size_t i : indices_) {
      if (DetectionRms(observations_[i], pose, size_, camera_) >= kBehindCamera) {
        rejected_[i] = true;
      } else {
        ++usable;
      }
    }
    return usable;
  }

  // Robust solves, each followed by rejecting the detections the solution
  // cannot explain, until none is rejected. Empty on success, else why not.
  std::string Solve(Eigen::Isometry3d* pose, int* rounds) {
    for (int round = 0; round < options_.max_rounds; ++round) {
      ++*rounds;
      std::array<double, 6> delta{0, 0, 0, 0, 0, 0};
      ceres::Problem problem;
      Build(*pose, &problem, delta.data(), true);
      const ceres::Solver::Options solver = QuietSolver(ceres::DENSE_QR, options_.max_iterations);
      ceres::Solver::Summary ceres_summary;
      ceres::Solve(solver, &problem, &ceres_summary);
      if (!ceres_summary.IsSolutionUsable()) return ceres_summary.BriefReport();
      *pose = Apply(*pose, delta.data());
      if (!RejectOutliers(*pose)) break;
    }
    return "";
  }

  TagEstimate Estimate(int id, const Eigen::Isometry3d& pose, double* sum_sq) {
    TagEstimate e;
    e.id = id;
    e.size_m = size_;
    e.map_from_tag = pose;
    double tag_sum_sq = 0.0;
    for (size_t i : indices_) {
      if (rejected_[i]) {
        ++e.detections_rejected;
        continue;
      }
      const double r = DetectionRms(observations_[i], pose, size_, camera_);
      tag_sum_sq += 4.0 * r * r;
      ++e.detections_used;
    }
    e.rms_px = e.detections_used > 0 ? std::sqrt(tag_sum_sq / (4.0 * e.detections_used)) : 0.0;
    *sum_sq += tag_sum_sq;
    if (options_.compute_covariance && e.detections_used > 0) {
      std::array<double, 6> zero{0, 0, 0, 0, 0, 0};
      ceres::Problem problem;
      Build(pose, &problem, zero.data(), false);
      ceres::Covariance::Options covariance_options;
      covariance_options.num_threads = 1;
      ceres::Covariance covariance(covariance_options);
      const std::vector<std::pair<const double*, const double*>> blocks = {{zero.data(), zero.data()}};
      if (covariance.Compute(blocks, &problem)) {
        double c[36];
        covariance.GetCovarianceBlock(zero.data(), zero.data(), c);
        StoreCovariance(c, &e);
      }
    }
    return e;
  }

 private:
  void Build(const Eigen::Isometry3d& pose, ceres::Problem* problem, double* delta, bool robust) const {
    for (size_t i : indices_) {
      if (rejected_[i]) continue;
      problem->AddResidualBlock(CornerReprojectionCost::Create(observations_[i], pose, size_, camera_),
                                robust ? new ceres::HuberLoss(options_.huber_px) : nullptr, delta);
    }
  }

  // True if a detection was rejected.
  bool RejectOutliers(const Eigen::Isometry3d& pose) {
    std::vector<double> rms;
    for (size_t i : indices_) {
      if (!rejected_[i]) rms.push_back(DetectionRms(observations_[i], pose, size_, camera_));
    }
    std::vector<double> sorted = rms;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit =
        std::max(options_.outlier_rms_px, options_.outlier_factor * sorted[sorted.size() / 2]);
    bool changed = false;
    size_t k = 0;
    for (size_t i : indices_) {
      if (rejected_[i]) continue;
      if (rms[k++] > limit && rms.size() > 1) {
        rejected_[i] = true;
        changed = true;
      }
    }
    return changed;
  }

  const std::vector<CornerObservation>& observations_;
  const std::vector<size_t>& indices_;
  double size_;
  const CameraModel& camera_;
  const BundleAdjustmentOptions& options_;
  std::vector<bool>& rejected_;
};

}  // namespace

BundleAdjustmentSummary AdjustTags(const std::vector<CornerObservation>& observations,
                                   const std::map<int, Eigen::Isometry3d>& initial_map_from_tag,
                                   const std::map<int, double>& size_m, const CameraModel& camera,
                                   const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  summary.rejected.assign(observations.size(), false);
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
  for (const auto& [id, indices] : by_tag) {
    TagAdjustment tag(observations, indices, size_m.at(id), camera, options, &summary.rejected);
    Eigen::Isometry3d pose = initial_map_from_tag.at(id);
    if (tag.RejectBehindCamera(pose) == 0) {
      summary.status = BundleStatus::kSolverFailed;
      summary.message = "tag " + std::to_string(id) + ": its start pose is behind every camera that saw it";
      return summary;
    }
    int rounds = 0;
    if (const std::string why = tag.Solve(&pose, &rounds); !why.empty()) {
      summary.status = BundleStatus::kSolverFailed;
      summary.message = "tag " + std::to_string(id) + ": " + why;
      return summary;
    }
    summary.rounds = std::max(summary.rounds, rounds);
    const TagEstimate e = tag.Estimate(id, pose, &sum_sq);
    corners += 4 * e.detections_used;
    summary.detections_used += e.detections_used;
    summary.detections_rejected += e.detections_rejected;
    summary.tags.push_back(e);
  }
  summary.rms_px = corners > 0 ? std::sqrt(sum_sq / corners) : 0.0;
  summary.status = BundleStatus::kOk;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

namespace {

// Connected groups of the pair graph among the adjusted tags (a face with
// three tags is one group), each listed by id.
std::map<int, std::vector<int>> FaceGroups(const std::vector<std::pair<int, int>>& pairs,
                                           const std::map<int, size_t>& index) {
  std::map<int, int> group;
  std::function<int(int)> root = [&](int id) { return group[id] == id ? id : group[id] = root(group[id]); };
  for (const auto& [a, b] : pairs) {
    if (!index.count(a) || !index.count(b)) continue;
    if (!group.count(a)) group[a] = a;
    if (!group.count(b)) group[b] = b;
    group[root(a)] = root(b);
  }
  std::map<int, std::vector<int>> members;
  for (const auto& entry : group) members[root(entry.first)].push_back(entry.first);
  return members;
}

// One face: its tags' poses adjusted together with the pairs held coplanar.
class FaceAdjustment {
 public:
  FaceAdjustment(const std::vector<int>& ids, const std::vector<CornerObservation>& observations,
                 const std::vector<std::pair<int, int>>& pairs, const std::map<int, size_t>& index,
                 const CameraModel& camera, const BundleAdjustmentOptions& bundle,
                 const FaceAdjustmentOptions& options, BundleAdjustmentSummary* summary)
      : ids_(ids),
        observations_(observations),
        pairs_(pairs),
        index_(index),
        camera_(camera),
        bundle_(bundle),
        options_(options),
        summary_(summary) {
    for (int id : ids) delta_[id] = {0, 0, 0, 0, 0, 0};
  }

  bool Solve() {
    ceres::Problem problem;
    Build(&problem, true);
    const ceres::Solver::Options solver = QuietSolver(ceres::DENSE_QR, bundle_.max_iterations);
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver, &problem, &ceres_summary);
    return ceres_summary.IsSolutionUsable();
  }

  // The face must explain the corners about as well as the tags alone:
  // empty if it does, else which tags got worse.
  std::string Disagreement() {
    std::string disagreement;
    for (int id : ids_) {
      const TagEstimate& t = Tag(id);
      adjusted_[id] = Apply(t.map_from_tag, delta_[id].data());
      double sum_sq = 0.0;
      int n = 0;
      for (size_t i = 0; i < observations_.size(); ++i) {
        if (observations_[i].tag_id != id || summary_->rejected[i]) continue;
        const double r = DetectionRms(observations_[i], adjusted_[id], t.size_m, camera_);
        sum_sq += r * r;
        ++n;
      }
      rms_[id] = n > 0 ? std::sqrt(sum_sq / n) : 0.0;
      if (rms_[id] > options_.max_rms_increase * t.rms_px + 0.01) {
        char buffer[160];
        std::snprintf(buffer, sizeof(buffer), "tag %d %.3f -> %.3f px", id, t.rms_px, rms_[id]);
        disagreement += (disagreement.empty() ? "" : ", ") + std::string(buffer);
      }
    }
    return disagreement;
  }

  // The adjusted poses into the summary, with their covariance if asked for.
  void Commit() {
    for (int id : ids_) {
      TagEstimate& t = Tag(id);
      t.map_from_tag = adjusted_[id];
      t.rms_px = rms_[id];
    }
    if (!bundle_.compute_covariance) return;
    for (auto& d : delta_) d.second = {0, 0, 0, 0, 0, 0};
    ceres::Problem linear;
    Build(&linear, false);
    ceres::Covariance::Options covariance_options;
    covariance_options.num_threads = 1;
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> blocks;
    blocks.reserve(ids_.size());
    for (int id : ids_) blocks.emplace_back(delta_[id].data(), delta_[id].data());
    if (!covariance.Compute(blocks, &linear)) return;
    for (int id : ids_) {
      double c[36];
      covariance.GetCovarianceBlock(delta_[id].data(), delta_[id].data(), c);
      StoreCovariance(c, &Tag(id));
    }
  }

 private:
  TagEstimate& Tag(int id) { return summary_->tags[index_.at(id)]; }

  void Build(ceres::Problem* problem, bool robust) {
    for (size_t i = 0; i < observations_.size(); ++i) {
      const auto d = delta_.find(observations_[i].tag_id);
      if (d == delta_.end() || summary_->rejected[i]) continue;
      const TagEstimate& t = Tag(observations_[i].tag_id);
      problem->AddResidualBlock(
          CornerReprojectionCost::Create(observations_[i], t.map_from_tag, t.size_m, camera_),
          robust ? new ceres::HuberLoss(bundle_.huber_px) : nullptr, d->second.data());
    }
    for (const auto& [a, b] : pairs_) {
      if (!delta_.count(a) || !delta_.count(b)) continue;
      problem->AddResidualBlock(
          FaceCoplanarityCost::Create(Tag(a).map_from_tag, Tag(b).map_from_tag, options_.face_flatness_m,
                                      RadFromDeg(options_.face_parallel_deg)),
          nullptr, delta_[a].data(), delta_[b].data());
    }
  }

  const std::vector<int>& ids_;
  const std::vector<CornerObservation>& observations_;
  const std::vector<std::pair<int, int>>& pairs_;
  const std::map<int, size_t>& index_;
  const CameraModel& camera_;
  const BundleAdjustmentOptions& bundle_;
  const FaceAdjustmentOptions& options_;
  BundleAdjustmentSummary* summary_;
  std::map<int, std::array<double, 6>> delta_;
  std::map<int, Eigen::Isometry3d> adjusted_;
  std::map<int, double> rms_;
};

}  // namespace

FaceAdjustmentSummary AdjustFaces(const std::vector<CornerObservation>& observations,
                                  const std::vector<std::pair<int, int>>& pairs, const CameraModel& camera,
                                  const BundleAdjustmentOptions& bundle, const FaceAdjustmentOptions& options,
                                  BundleAdjustmentSummary* summary) {
  FaceAdjustmentSummary out;
  std::map<int, size_t> index;
  for (size_t k = 0; k < summary->tags.size(); ++k) index[summary->tags[k].id] = k;
  for (const auto& entry : FaceGroups(pairs, index)) {
    const std::vector<int>& ids = entry.second;
    ++out.faces;
    FaceAdjustment face(ids, observations, pairs, index, camera, bundle, options, summary);
    if (!face.Solve()) {
      out.notes.push_back("face of tag " + std::to_string(ids[0]) +
                          ": solver failed, kept the per-tag solution");
      continue;
    }
    if (const std::string disagreement = face.Disagreement(); !disagreement.empty()) {
      ++out.faces_disagreeing;
      out.notes.push_back("face of tags " + std::to_string(ids.front()) + "..." + std::to_string(ids.back()) +
                          " is not flat to the data (" + disagreement + "): kept the per-tag solution");
      continue;
    }
    ++out.faces_adjusted;
    face.Commit();
  }
  double sum_sq = 0.0;
  int used = 0;
  for (const TagEstimate& t : summary->tags) {
    sum_sq += t.rms_px * t.rms_px * t.detections_used;
    used += t.detections_used;
  }
  summary->rms_px = used > 0 ? std::sqrt(sum_sq / used) : 0.0;
  return out;
}

namespace {

// The cameras' poses (x, y, yaw per image) and the camera mount refined with
// the tags, each under a prior around the recorded values.
class CameraRefinement {
 public:
  CameraRefinement(const std::vector<CornerObservation>& observations,
                   const Eigen::Isometry3d& base_from_camera, const CameraModel& camera,
                   const BundleAdjustmentOptions& bundle, const CameraRefinementOptions& options,
                   BundleAdjustmentSummary* summary)
      : observations_(observations),
        base_from_camera_(base_from_camera),
        camera_(camera),
        bundle_(bundle),
        options_(options),
        summary_(summary) {
    for (size_t k = 0; k < summary->tags.size(); ++k) index_[summary->tags[k].id] = k;
    for (size_t i = 0; i < observations.size(); ++i) {
      if (!Kept(i)) continue;
      tag_delta_[observations[i].tag_id] = {0, 0, 0, 0, 0, 0};
      pose_delta_[observations[i].image] = {0, 0, 0};
    }
  }

  bool HasDetections() const { return !tag_delta_.empty(); }

  // Empty on success, else why not.
  std::string Solve() {
    ceres::Problem problem;
    Build(&problem, true);
    const ceres::Solver::Options solver = QuietSolver(ceres::SPARSE_NORMAL_CHOLESKY, bundle_.max_iterations);
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver, &problem, &ceres_summary);
    return ceres_summary.IsSolutionUsable() ? "" : "solver failed: " + ceres_summary.BriefReport();
  }

  // The mount and the largest pose corrections.
  void ReadCorrections(CameraRefinementSummary* out) const {
    out->images = static_cast<int>(pose_delta_.size());
    Eigen::Isometry3d mount_correction = Eigen::Isometry3d::Identity();
    mount_correction.translation() = Eigen::Vector3d(mount_[0], mount_[1], mount_[2]);
    const Eigen::Vector3d w(mount_[3], mount_[4], mount_[5]);
    if (w.norm() > 0.0) mount_correction.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
    out->base_from_camera = base_from_camera_ * mount_correction;
    out->extrinsic_shift_m = Eigen::Vector3d(mount_[0], mount_[1], mount_[2]).norm();
    out->extrinsic_rotation_deg = w.norm() / kRadPerDeg;
    for (const auto& [image, delta] : pose_delta_) {
      out->max_pose_shift_m = std::max(out->max_pose_shift_m, std::hypot(delta[0], delta[1]));
      out->max_pose_yaw_deg = std::max(out->max_pose_yaw_deg, std::abs(delta[2]) / kRadPerDeg);
    }
  }

  // Tags and their RMS with the refined cameras.
  void UpdateTags(CameraRefinementSummary* out) {
    double sum_sq = 0.0;
    int used = 0;
    for (auto& [id, delta] : tag_delta_) {
      TagEstimate& t = summary_->tags[index_.at(id)];
      t.map_from_tag = Apply(t.map_from_tag, delta.data());
      double tag_sum = 0.0;
      int n = 0;
      for (size_t i = 0; i < observations_.size(); ++i) {
        const CornerObservation& o = observations_[i];
        if (o.tag_id != id || summary_->rejected[i]) continue;
        const auto& p = pose_delta_.at(o.image);
        Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
        correction.linear() = Eigen::AngleAxisd(p[2], Eigen::Vector3d::UnitZ()).matrix();
        correction.translation() = Eigen::Vector3d(p[0], p[1], 0.0);
        CornerObservation refined = o;
        refined.map_from_camera = o.map_from_base * correction * out->base_from_camera;
        out->map_from_base[o.image] = o.map_from_base * correction;
        const double r = DetectionRms(refined, t.map_from_tag, t.size_m, camera_);
        tag_sum += r * r;
        ++n;
      }
      t.rms_px = n > 0 ? std::sqrt(tag_sum / n) : 0.0;
      sum_sq += tag_sum;
      used += n;
    }
    summary_->rms_px = used > 0 ? std::sqrt(sum_sq / used) : 0.0;
  }

  // Marginals at the solution: re-linearised there (deltas back to zero
  // around the updated tags; cameras keep their solved corrections).
  void ComputeCovariance() {
    for (auto& entry : tag_delta_) entry.second = {0, 0, 0, 0, 0, 0};
    ceres::Problem linear;
    Build(&linear, false);
    ceres::Covariance::Options covariance_options;
    covariance_options.num_threads = 1;
    covariance_options.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> blocks;
    blocks.reserve(tag_delta_.size());
    for (auto& entry : tag_delta_) blocks.emplace_back(entry.second.data(), entry.second.data());
    if (!covariance.Compute(blocks, &linear)) return;
    for (auto& [id, delta] : tag_delta_) {
      double c[36];
      covariance.GetCovarianceBlock(delta.data(), delta.data(), c);
      StoreCovariance(c, &summary_->tags[index_.at(id)]);
    }
  }

 private:
  bool Kept(size_t i) const { return !summary_->rejected[i] && index_.count(observations_[i].tag_id); }

  void Build(ceres::Problem* problem, bool robust) {
    for (size_t i = 0; i < observations_.size(); ++i) {
      const CornerObservation& o = observations_[i];
      if (!Kept(i)) continue;
      const TagEstimate& t = summary_->tags[index_.at(o.tag_id)];
      problem->AddResidualBlock(
          CameraCornerCost::Create(o, t.map_from_tag, base_from_camera_, t.size_m, camera_),
          robust ? new ceres::HuberLoss(bundle_.huber_px) : nullptr, tag_delta_[o.tag_id].data(),
          pose_delta_[o.image].data(), mount_.data());
    }
    for (auto& [image, delta] : pose_delta_) {
      if (options_.refine_poses) {
        problem->AddResidualBlock(
            ZeroPriorCost<3>::Create({1.0 / options_.pose_sigma_m, 1.0 / options_.pose_sigma_m,
                                      1.0 / (options_.pose_sigma_deg * kRadPerDeg)}),
            nullptr, delta.data());
      } else {
        problem->SetParameterBlockConstant(delta.data());
      }
    }
    if (options_.refine_extrinsics) {
      const double m = 1.0 / options_.extrinsic_sigma_m,
                   r = 1.0 / (options_.extrinsic_sigma_deg * kRadPerDeg);
      problem->AddResidualBlock(ZeroPriorCost<6>::Create({m, m, m, r, r, r}), nullptr, mount_.data());
    } else {
      problem->SetParameterBlockConstant(mount_.data());
    }
  }

  const std::vector<CornerObservation>& observations_;
  const Eigen::Isometry3d& base_from_camera_;
  const CameraModel& camera_;
  const BundleAdjustmentOptions& bundle_;
  const CameraRefinementOptions& options_;
  BundleAdjustmentSummary* summary_;
  std::map<int, size_t> index_;
  std::map<int, std::array<double, 6>> tag_delta_;
  std::map<int, std::array<double, 3>> pose_delta_;
  std::array<double, 6> mount_{0, 0, 0, 0, 0, 0};
};

}  // namespace

CameraRefinementSummary RefineCameras(const std::vector<CornerObservation>& observations,
                                      const Eigen::Isometry3d& base_from_camera, const CameraModel& camera,
                                      const BundleAdjustmentOptions& bundle,
                                      const CameraRefinementOptions& options,
                                      BundleAdjustmentSummary* summary) {
  CameraRefinementSummary out;
  out.base_from_camera = base_from_camera;
  out.rms_before_px = summary->rms_px;
  if (!options.Any()) {
    out.message = "nothing to refine";
    return out;
  }
  CameraRefinement refinement(observations, base_from_camera, camera, bundle, options, summary);
  if (!refinement.HasDetections()) {
    out.message = "no detections kept";
    return out;
  }
  if (const std::string why = refinement.Solve(); !why.empty()) {
    out.message = why;
    return out;
  }
  out.ran = true;
  refinement.ReadCorrections(&out);
  refinement.UpdateTags(&out);
  out.rms_after_px = summary->rms_px;
  if (bundle.compute_covariance) refinement.ComputeCovariance();
  return out;
}

}  // namespace twintag::tagdb
