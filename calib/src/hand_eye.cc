#include "twintag/calib/hand_eye.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <optional>
#include <stdexcept>

#include "twintag/common/angles.h"
#include "twintag/common/plumb_bob.h"

namespace twintag::calib {

std::string HandEyeOptions::Check() const {
  if (!(max_pose_gap_s > 0.0)) return "max_pose_gap_s must be > 0";
  if (min_corners_per_view < 6) return "min_corners_per_view must be >= 6";
  if (!(outlier_sigmas > 0.0) || !(min_outlier_px > 0.0)) return "outlier limits must be > 0";
  if (min_views < 3) return "min_views must be >= 3";
  return "";
}

namespace {

// A grid corner in one view against base_from_camera (q, t) and
// target_from_grid (q, t), the view's target_from_base fixed.
struct RigCornerCost {
  RigCornerCost(const Eigen::Isometry3d& base_from_target, const Eigen::Vector3d& point_in_grid,
                const Eigen::Vector2d& pixel)
      : base_from_target_(base_from_target), point_in_grid_(point_in_grid), pixel_(pixel) {}

  // intrinsics: fx fy cx cy; distortion: plumb_bob.
  template <typename T>
  bool operator()(const T* camera_q, const T* camera_t, const T* grid_q, const T* grid_t, const T* intrinsics,
                  const T* distortion, T* residual) const {
    using Quaternion = Eigen::Quaternion<T>;
    using Vector3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Quaternion> base_from_camera_q(camera_q), target_from_grid_q(grid_q);
    const Eigen::Map<const Vector3> base_from_camera_t(camera_t), target_from_grid_t(grid_t);
    const Vector3 point_in_target = target_from_grid_q * point_in_grid_.cast<T>() + target_from_grid_t;
    const Vector3 point_in_base =
        base_from_target_.linear().cast<T>() * point_in_target + base_from_target_.translation().cast<T>();
    const Vector3 point_in_camera = base_from_camera_q.conjugate() * (point_in_base - base_from_camera_t);
    const T x = point_in_camera.x() / point_in_camera.z(), y = point_in_camera.y() / point_in_camera.z();
    T xd, yd;
    PlumbBobDistort(distortion, x, y, &xd, &yd);
    residual[0] = intrinsics[0] * xd + intrinsics[2] - T(pixel_.x());
    residual[1] = intrinsics[1] * yd + intrinsics[3] - T(pixel_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Isometry3d& base_from_target,
                                     const Eigen::Vector3d& point_in_grid, const Eigen::Vector2d& pixel) {
    return new ceres::AutoDiffCostFunction<RigCornerCost, 2, 4, 3, 4, 3, 4, 5>(
        new RigCornerCost(base_from_target, point_in_grid, pixel));
  }

 private:
  Eigen::Isometry3d base_from_target_;
  Eigen::Vector3d point_in_grid_;
  Eigen::Vector2d pixel_;
};

// The view's board pose by PnP with `camera`: IPPE then Levenberg-Marquardt,
// or LM alone from `start`; nullopt if PnP fails.
std::optional<Eigen::Isometry3d> BoardPose(const BoardView& view, const CameraModel& camera,
                                           const Eigen::Isometry3d* start = nullptr) {
  const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = camera.distortion[i];
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const BoardCorner& c : view.corners) {
    object.emplace_back(c.point_in_grid.x(), c.point_in_grid.y(), c.point_in_grid.z());
    image.emplace_back(c.pixel.x(), c.pixel.y());
  }
  cv::Mat rvec, tvec, r;
  if (start == nullptr) {
    if (!cv::solvePnP(object, image, k, d, rvec, tvec, false, cv::SOLVEPNP_IPPE)) return std::nullopt;
  } else {
    cv::eigen2cv(Eigen::Matrix3d(start->linear()), r);
    cv::Rodrigues(r, rvec);
    cv::eigen2cv(Eigen::Vector3d(start->translation()), tvec);
  }
  cv::solvePnPRefineLM(object, image, k, d, rvec, tvec);
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(r, rotation);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return pose;
}

double AngleDeg(const Eigen::Matrix3d& r) { return DegFromRad(Eigen::AngleAxisd(r).angle()); }

Eigen::Quaterniond MeanRotation(const std::vector<Eigen::Quaterniond>& qs) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Eigen::Quaterniond& q : qs) {
    Eigen::Vector4d v = q.coeffs();
    if (v.dot(qs.front().coeffs()) < 0.0) v = -v;
    sum += v;
  }
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// The rig calibration as a state: which views are used, and the parameters
// (camera mount base_from_camera, the board on its target target_from_grid,
// and the intrinsics, fixed unless refined).
class HandEye {
 public:
  HandEye(const std::vector<BoardView>& views, const CameraModel& camera, const HandEyeOptions& options,
          HandEyeSummary* summary)
      : views_(views),
        camera_(camera),
        options_(options),
        summary_(summary),
        camera_from_grid_(views.size()),
        target_from_base_(views.size()),
        inlier_(views.size()),
        intrinsics_{camera.fx, camera.fy, camera.cx, camera.cy},
        distortion_(camera.distortion) {}

  // Views with enough corners, a rig (and board) pose at their time and a
  // PnP board pose; false when fewer than min_views remain.
  bool SelectViews(const std::vector<double>& view_times, const std::vector<TimedPose3>& world_from_base,
                   const std::vector<TimedPose3>& world_from_target) {
    summary_->views.resize(views_.size());
    for (size_t v = 0; v < views_.size(); ++v) {
      HandEyeView& out = summary_->views[v];
      out.file = views_[v].file;
      out.t = view_times[v];
      out.corners = static_cast<int>(views_[v].corners.size());
      out.why = Place(v, view_times[v], world_from_base, world_from_target);
      if (!out.why.empty()) continue;
      double sum_sq = 0.0;
      for (const BoardCorner& c : views_[v].corners) {
        const auto p = camera_.Project(camera_from_grid_[v] * c.point_in_grid);
        sum_sq += p ? (*p - c.pixel).squaredNorm() : 1e6;
      }
      out.pnp_rms_px = std::sqrt(sum_sq / out.corners);
      out.used = true;
      used_.push_back(v);
    }
    if (static_cast<int>(used_.size()) >= options_.min_views) return true;
    Fail(HandEyeStatus::kTooFewViews, std::to_string(used_.size()) +
                                          " views with a board pose and a rig pose (need " +
                                          std::to_string(options_.min_views) + ")");
    return false;
  }

  // Park-Martin for the start ("gripper" = base in the target frame).
  void StartParkMartin() {
    std::vector<cv::Mat> r_base, t_base, r_grid, t_grid;
    for (size_t v : used_) {
      cv::Mat rb, tb, rg, tg;
      cv::eigen2cv(Eigen::Matrix3d(target_from_base_[v].linear()), rb);
      cv::eigen2cv(Eigen::Vector3d(target_from_base_[v].translation()), tb);
      cv::eigen2cv(Eigen::Matrix3d(camera_from_grid_[v].linear()), rg);
      cv::eigen2cv(Eigen::Vector3d(camera_from_grid_[v].translation()), tg);
      r_base.push_back(rb);
      t_base.push_back(tb);
      r_grid.push_back(rg);
      t_grid.push_back(tg);
    }
    cv::Mat r_x, t_x;
    cv::calibrateHandEye(r_base, t_base, r_grid, t_grid, r_x, t_x, cv::CALIB_HAND_EYE_PARK);
    Eigen::Matrix3d rx;
    Eigen::Vector3d tx;
    cv::cv2eigen(r_x, rx);
    cv::cv2eigen(t_x, tx);
    camera_q_ = Eigen::Quaterniond(rx);
    camera_t_ = tx;
    std::vector<Eigen::Quaterniond> grid_rotations;
    grid_t_ = Eigen::Vector3d::Zero();
    for (size_t v : used_) {
      Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
      x.linear() = rx;
      x.translation() = tx;
      const Eigen::Isometry3d target_from_grid = target_from_base_[v] * x * camera_from_grid_[v];
      grid_rotations.emplace_back(target_from_grid.linear());
      grid_t_ += target_from_grid.translation();
    }
    grid_q_ = MeanRotation(grid_rotations);
    grid_t_ /= static_cast<double>(used_.size());
    for (size_t v : used_) inlier_[v].assign(views_[v].corners.size(), true);
  }

  // Rounds of adjustment and corner rejection until nothing changes.
  bool Refine() {
    constexpr int kRounds = 3;
    for (int round = 0; round < kRounds; ++round) {
      ceres::Problem problem;
      Build(&problem);
      ceres::Solver::Options solver;
      solver.linear_solver_type = ceres::DENSE_QR;
      solver.max_num_iterations = 100;
      ceres::Solver::Summary result;
      ceres::Solve(solver, &problem, &result);
      if (!result.IsSolutionUsable()) {
        Fail(HandEyeStatus::kFailed, "the adjustment failed: " + result.message);
        return false;
      }
      std::vector<double> components;
      for (size_t v : used_) {
        for (size_t i = 0; i < views_[v].corners.size(); ++i) {
          if (!inlier_[v][i]) continue;
          const Eigen::Vector2d r = Residual(v, views_[v].corners[i]);
          components.push_back(std::abs(r.x()));
          components.push_back(std::abs(r.y()));
        }
      }
      const double limit =
          std::max(options_.min_outlier_px, options_.outlier_sigmas * 1.4826 * Percentile(components, 0.5));
      bool changed = false;
      for (size_t v : used_) {
        for (size_t i = 0; i < views_[v].corners.size(); ++i) {
          const bool keep = Residual(v, views_[v].corners[i]).norm() <= limit;
          changed |= keep != inlier_[v][i];
          inlier_[v][i] = keep;
        }
      }
      if (!changed) break;
    }
    return true;
  }

  // Residuals, the solution, its uncertainty, and how the board's relative
  // motions agree with the rig's through it.
  void Finish() {
    double total_sq = 0.0;
    for (size_t v : used_) {
      double sum_sq = 0.0;
      int n = 0;
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        if (!inlier_[v][i]) continue;
        sum_sq += Residual(v, views_[v].corners[i]).squaredNorm();
        ++n;
      }
      summary_->views[v].rms_px = n > 0 ? std::sqrt(sum_sq / n) : 0.0;
      total_sq += sum_sq;
      summary_->corners_used += n;
    }
    summary_->views_used = static_cast<int>(used_.size());
    summary_->rms_px = std::sqrt(total_sq / std::max(1, summary_->corners_used));
    summary_->base_from_camera.linear() = camera_q_.normalized().toRotationMatrix();
    summary_->base_from_camera.translation() = camera_t_;
    summary_->camera = camera_;
    summary_->camera.fx = intrinsics_[0];
    summary_->camera.fy = intrinsics_[1];
    summary_->camera.cx = intrinsics_[2];
    summary_->camera.cy = intrinsics_[3];
    summary_->camera.distortion = distortion_;
    summary_->target_from_grid.linear() = grid_q_.normalized().toRotationMatrix();
    summary_->target_from_grid.translation() = grid_t_;
    ComputeSigmas(total_sq);
    ScorePairs();
    summary_->status = HandEyeStatus::kSolved;
  }

 private:
  void Fail(HandEyeStatus status, const std::string& message) {
    summary_->status = status;
    summary_->message = message;
  }

  // Empty if the view can be used, else why not.
  std::string Place(size_t v, double t, const std::vector<TimedPose3>& world_from_base,
                    const std::vector<TimedPose3>& world_from_target) {
    if (static_cast<int>(views_[v].corners.size()) < options_.min_corners_per_view)
      return "only " + std::to_string(views_[v].corners.size()) + " corners";
    const auto base = InterpolatePose3(world_from_base, t, options_.max_pose_gap_s);
    if (!base) return "no rig pose at its time";
    Eigen::Isometry3d world_from_target_now = Eigen::Isometry3d::Identity();
    if (!world_from_target.empty()) {
      const auto target = InterpolatePose3(world_from_target, t, options_.max_pose_gap_s);
      if (!target) return "no board pose at its time";
      world_from_target_now = *target;
    }
    target_from_base_[v] = world_from_target_now.inverse() * *base;
    const auto pose = BoardPose(views_[v], camera_);
    if (!pose) return "no board pose (PnP failed)";
    camera_from_grid_[v] = *pose;
    return "";
  }

  Eigen::Vector2d Residual(size_t v, const BoardCorner& c) {
    Eigen::Vector2d r;
    RigCornerCost cost(target_from_base_[v].inverse(), c.point_in_grid, c.pixel);
    cost(camera_q_.coeffs().data(), camera_t_.data(), grid_q_.coeffs().data(), grid_t_.data(),
         intrinsics_.data(), distortion_.data(), r.data());
    return r;
  }

  void Build(ceres::Problem* problem) {
    for (size_t v : used_) {
      const Eigen::Isometry3d base_from_target = target_from_base_[v].inverse();
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        if (!inlier_[v][i]) continue;
        const BoardCorner& c = views_[v].corners[i];
        problem->AddResidualBlock(RigCornerCost::Create(base_from_target, c.point_in_grid, c.pixel), nullptr,
                                  camera_q_.coeffs().data(), camera_t_.data(), grid_q_.coeffs().data(),
                                  grid_t_.data(), intrinsics_.data(), distortion_.data());
      }
    }
    if (!options_.refine_intrinsics) {
      problem->SetParameterBlockConstant(intrinsics_.data());
      problem->SetParameterBlockConstant(distortion_.data());
    }
    problem->SetManifold(camera_q_.coeffs().data(), new ceres::EigenQuaternionManifold);
    problem->SetManifold(grid_q_.coeffs().data(), new ceres::EigenQuaternionManifold);
  }

  void ComputeSigmas(double total_sq) {
    ceres::Problem problem;
    Build(&problem);
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.null_space_rank = -1;  // A weak direction gets a large sigma, not an error.
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {camera_q_.coeffs().data(), camera_q_.coeffs().data()}, {camera_t_.data(), camera_t_.data()}};
    if (!covariance.Compute(blocks, &problem)) return;
    const int n = 2 * summary_->corners_used, p = options_.refine_intrinsics ? 21 : 12;
    const double scale = n > p ? total_sq / (n - p) : 1.0;
    double cq[9], ct[9];
    covariance.GetCovarianceBlockInTangentSpace(camera_q_.coeffs().data(), camera_q_.coeffs().data(), cq);
    covariance.GetCovarianceBlock(camera_t_.data(), camera_t_.data(), ct);
    for (int i = 0; i < 3; ++i) {
      // The quaternion manifold's tangent is half the rotation vector.
      summary_->rotation_sigma_deg[i] = DegFromRad(2.0 * std::sqrt(std::max(0.0, cq[4 * i] * scale)));
      summary_->translation_sigma_m[i] = std::sqrt(std::max(0.0, ct[4 * i] * scale));
    }
  }

  // Pairs: the board's relative motion against the rig's through the fit.
  void ScorePairs() {
    // With refined intrinsics the board's own poses are recomputed with them.
    if (options_.refine_intrinsics) {
      for (size_t v : used_) {
        if (const auto pose = BoardPose(views_[v], summary_->camera, &camera_from_grid_[v]))
          camera_from_grid_[v] = *pose;
      }
    }
    const Eigen::Isometry3d& base_from_camera = summary_->base_from_camera;
    std::vector<double> rotation_errors, translation_errors, angle_errors;
    for (size_t a = 0; a < used_.size(); ++a) {
      for (size_t b = a + 1; b < used_.size(); ++b) {
        const size_t i = used_[a], j = used_[b];
        const Eigen::Isometry3d from_board = camera_from_grid_[i] * camera_from_grid_[j].inverse();
        const Eigen::Isometry3d from_rig =
            (target_from_base_[i] * base_from_camera).inverse() * (target_from_base_[j] * base_from_camera);
        rotation_errors.push_back(AngleDeg(from_board.linear().transpose() * from_rig.linear()));
        // The angle of a relative rotation does not depend on the mounting.
        const Eigen::Matrix3d rig_motion =
            (target_from_base_[i].linear().transpose() * target_from_base_[j].linear());
        angle_errors.push_back(std::abs(AngleDeg(from_board.linear()) - AngleDeg(rig_motion)));
        translation_errors.push_back((from_board.translation() - from_rig.translation()).norm());
      }
    }
    summary_->pairs = static_cast<int>(rotation_errors.size());
    summary_->median_rotation_error_deg = Percentile(rotation_errors, 0.5);
    summary_->p90_rotation_error_deg = Percentile(rotation_errors, 0.9);
    summary_->median_translation_error_m = Percentile(translation_errors, 0.5);
    summary_->median_angle_error_deg = Percentile(angle_errors, 0.5);
  }

  const std::vector<BoardView>& views_;
  const CameraModel& camera_;
  const HandEyeOptions& options_;
  HandEyeSummary* summary_;
  std::vector<size_t> used_;
  std::vector<Eigen::Isometry3d> camera_from_grid_, target_from_base_;
  std::vector<std::vector<bool>> inlier_;
  Eigen::Quaterniond camera_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d camera_t_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond grid_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d grid_t_ = Eigen::Vector3d::Zero();
  std::array<double, 4> intrinsics_;
  std::array<double, 5> distortion_;
};

}  // namespace

HandEyeSummary CalibrateHandEye(const std::vector<BoardView>& views, const std::vector<double>& view_times,
                                const CameraModel& camera, const std::vector<TimedPose3>& world_from_base,
                                const std::vector<TimedPose3>& world_from_target,
                                const HandEyeOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  if (views.size() != view_times.size()) throw std::invalid_argument("one time per view");
  HandEyeSummary summary;
  HandEye hand_eye(views, camera, options, &summary);
  if (!hand_eye.SelectViews(view_times, world_from_base, world_from_target)) return summary;
  hand_eye.StartParkMartin();
  if (hand_eye.Refine()) hand_eye.Finish();
  return summary;
}

}  // namespace twintag::calib
