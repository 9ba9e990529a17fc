#include "twintag/calib/camera_calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "twintag/common/plumb_bob.h"

namespace twintag::calib {

DistortionModel ParseDistortionModel(const std::string& name) {
  for (DistortionModel m : {DistortionModel::kPlumbBob, DistortionModel::kRadTan4, DistortionModel::kNone}) {
    if (name == DistortionModelName(m)) return m;
  }
  throw std::invalid_argument("unknown distortion model '" + name + "' (known: plumb_bob, radtan4, none)");
}

std::string CameraCalibrationOptions::Check() const {
  if (min_corners_per_view < 6) return "min_corners_per_view must be >= 6";
  if (!(outlier_sigmas > 0.0)) return "outlier_sigmas must be > 0";
  if (!(min_outlier_px > 0.0)) return "min_outlier_px must be > 0";
  if (!(max_view_rms_px > 0.0)) return "max_view_rms_px must be > 0";
  if (max_rounds < 1) return "max_rounds must be >= 1";
  return "";
}

namespace {

constexpr int kMinViews = 3;

// A grid corner seen in one view, against intrinsics (fx fy cx cy), the
// plumb_bob coefficients and the view's camera_from_grid (angle-axis, t).
struct GridCornerCost {
  GridCornerCost(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point_in_grid)
      : pixel_(pixel), point_in_grid_(point_in_grid) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* distortion, const T* camera_from_grid, T* residual) const {
    const T point[3] = {T(point_in_grid_.x()), T(point_in_grid_.y()), T(point_in_grid_.z())};
    T point_in_camera[3];
    ceres::AngleAxisRotatePoint(camera_from_grid, point, point_in_camera);
    for (int i = 0; i < 3; ++i) point_in_camera[i] += camera_from_grid[3 + i];
    const T x = point_in_camera[0] / point_in_camera[2], y = point_in_camera[1] / point_in_camera[2];
    T xd, yd;
    PlumbBobDistort(distortion, x, y, &xd, &yd);
    residual[0] = intrinsics[0] * xd + intrinsics[2] - T(pixel_.x());
    residual[1] = intrinsics[1] * yd + intrinsics[3] - T(pixel_.y());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point_in_grid) {
    return new ceres::AutoDiffCostFunction<GridCornerCost, 2, 4, 5, 6>(
        new GridCornerCost(pixel, point_in_grid));
  }

 private:
  Eigen::Vector2d pixel_;
  Eigen::Vector3d point_in_grid_;
};

Eigen::Isometry3d PoseFromParams(const std::array<double, 6>& p) {
  const Eigen::Vector3d aa(p[0], p[1], p[2]);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (aa.norm() > 0.0) pose.linear() = Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
  return pose;
}

Eigen::Vector2d Project(const std::array<double, 4>& k, const std::array<double, 5>& d,
                        const std::array<double, 6>& pose, const Eigen::Vector3d& point) {
  Eigen::Vector2d r;
  GridCornerCost cost(Eigen::Vector2d::Zero(), point);
  cost(k.data(), d.data(), pose.data(), r.data());
  return r;
}

}  // namespace

CameraCalibrationSummary CalibrateCamera(const std::vector<BoardView>& views,
                                         const CameraCalibrationOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  CameraCalibrationSummary summary;
  summary.views.resize(views.size());
  std::vector<bool> active(views.size(), false);
  std::vector<std::vector<bool>> inlier(views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    summary.views[v].file = views[v].file;
    summary.views[v].corners = static_cast<int>(views[v].corners.size());
    inlier[v].assign(views[v].corners.size(), true);
    if (summary.views[v].corners < options.min_corners_per_view) {
      summary.views[v].rejected = true;
      summary.views[v].why = "only " + std::to_string(summary.views[v].corners) + " corners";
    } else {
      active[v] = true;
    }
  }
  auto count_active = [&]() { return static_cast<int>(std::count(active.begin(), active.end(), true)); };
  if (count_active() < kMinViews || views.empty()) {
    summary.status = CalibrationStatus::kTooFewViews;
    summary.message = std::to_string(count_active()) + " views with at least " +
                      std::to_string(options.min_corners_per_view) + " corners (need " +
                      std::to_string(kMinViews) + ")";
    return summary;
  }
  const int width = views.front().width, height = views.front().height;

  // OpenCV's closed form + LM for the start.
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<size_t> cv_index;
  for (size_t v = 0; v < views.size(); ++v) {
    if (!active[v]) continue;
    object_points.emplace_back();
    image_points.emplace_back();
    for (const BoardCorner& c : views[v].corners) {
      object_points.back().emplace_back(c.point_in_grid.x(), c.point_in_grid.y(), c.point_in_grid.z());
      image_points.back().emplace_back(c.pixel.x(), c.pixel.y());
    }
    cv_index.push_back(v);
  }
  int flags = 0;
  if (options.model == DistortionModel::kRadTan4) flags |= cv::CALIB_FIX_K3;
  if (options.model == DistortionModel::kNone) {
    flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
  }
  cv::Mat k_cv, d_cv;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::calibrateCamera(object_points, image_points, cv::Size(width, height), k_cv, d_cv, rvecs, tvecs,
                        flags);
  } catch (const cv::Exception& e) {
    summary.status = CalibrationStatus::kFailed;
    summary.message = std::string("OpenCV's initial calibration failed: ") + e.what();
    return summary;
  }
  std::array<double, 4> k = {k_cv.at<double>(0, 0), k_cv.at<double>(1, 1), k_cv.at<double>(0, 2),
                             k_cv.at<double>(1, 2)};
  std::array<double, 5> d{};
  for (int i = 0; i < 5 && i < d_cv.cols * d_cv.rows; ++i) d[i] = d_cv.at<double>(i);
  if (options.model == DistortionModel::kRadTan4) d[4] = 0.0;
  if (options.model == DistortionModel::kNone) d.fill(0.0);
  std::vector<std::array<double, 6>> poses(views.size(), std::array<double, 6>{0, 0, 0, 0, 0, 1});
  for (size_t i = 0; i < cv_index.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      poses[cv_index[i]][j] = rvecs[i].at<double>(j);
      poses[cv_index[i]][3 + j] = tvecs[i].at<double>(j);
    }
  }

  // Every inlier corner of every active view; the model's fixed coefficients.
  auto build = [&](ceres::Problem* problem) {
    for (size_t v = 0; v < views.size(); ++v) {
      if (!active[v]) continue;
      for (size_t i = 0; i < views[v].corners.size(); ++i) {
        if (!inlier[v][i]) continue;
        const BoardCorner& c = views[v].corners[i];
        problem->AddResidualBlock(GridCornerCost::Create(c.pixel, c.point_in_grid), nullptr, k.data(),
                                  d.data(), poses[v].data());
      }
    }
    if (options.model == DistortionModel::kNone) {
      problem->SetParameterBlockConstant(d.data());
    } else if (options.model == DistortionModel::kRadTan4) {
      problem->SetManifold(d.data(), new ceres::SubsetManifold(5, {4}));
    }
  };
  ceres::Solver::Summary last;
  for (int round = 0; round < options.max_rounds; ++round) {
    ceres::Problem problem;
    build(&problem);
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::SPARSE_SCHUR;
    solver.max_num_iterations = 100;
    solver.function_tolerance = 1e-12;
    solver.parameter_tolerance = 1e-12;
    ceres::Solve(solver, &problem, &last);
    if (!last.IsSolutionUsable()) {
      summary.status = CalibrationStatus::kFailed;
      summary.message = "the bundle adjustment failed: " + last.message;
      return summary;
    }
    // Robust scale of the residuals, then outliers and bad views.
    std::vector<double> abs_components;
    for (size_t v = 0; v < views.size(); ++v) {
      if (!active[v]) continue;
      for (size_t i = 0; i < views[v].corners.size(); ++i) {
        if (!inlier[v][i]) continue;
        const BoardCorner& c = views[v].corners[i];
        const Eigen::Vector2d r = Project(k, d, poses[v], c.point_in_grid) - c.pixel;
        abs_components.push_back(std::abs(r.x()));
        abs_components.push_back(std::abs(r.y()));
      }
    }
    std::nth_element(abs_components.begin(), abs_components.begin() + abs_components.size() / 2,
                     abs_components.end());
    const double sigma = 1.4826 * abs_components[abs_components.size() / 2];
    const double limit = std::max(options.min_outlier_px, options.outlier_sigmas * sigma);
    // Corner outliers everywhere; of the views that fail, only the worst is
    // rejected per round (one wrong view skews the others' residuals).
    bool changed = false;
    size_t worst = views.size();
    double worst_rms = 0.0;
    std::string worst_why;
    for (size_t v = 0; v < views.size(); ++v) {
      if (!active[v]) continue;
      int used = 0;
      double sum_sq = 0.0;
      for (size_t i = 0; i < views[v].corners.size(); ++i) {
        const BoardCorner& c = views[v].corners[i];
        const double r = (Project(k, d, poses[v], c.point_in_grid) - c.pixel).norm();
        const bool keep = r <= limit;
        changed |= keep != inlier[v][i];
        inlier[v][i] = keep;
        if (keep) {
          ++used;
          sum_sq += r * r;
        }
      }
      const double rms = used > 0 ? std::sqrt(sum_sq / used) : 1e9;
      const bool fails = used < options.min_corners_per_view || rms > options.max_view_rms_px;
      // Rank failing views by how much of them is lost, then by rms.
      const double badness = (1.0 - static_cast<double>(used) / summary.views[v].corners) * 1e3 + rms;
      if (fails && badness > worst_rms) {
        worst = v;
        worst_rms = badness;
        char why[160];
        std::snprintf(why, sizeof(why), "%d of %d corners within %.2f px, rms %.3f px", used,
                      summary.views[v].corners, limit, rms);
        worst_why = why;
      }
    }
    if (worst < views.size()) {
      active[worst] = false;
      changed = true;
      summary.views[worst].rejected = true;
      summary.views[worst].why = worst_why;
      for (size_t v = 0; v < views.size(); ++v) inlier[v].assign(views[v].corners.size(), true);
    }
    if (count_active() < kMinViews) {
      summary.status = CalibrationStatus::kTooFewViews;
      summary.message = "fewer than 3 views left after outlier rejection";
      return summary;
    }
    if (!changed) break;
  }

  // Final figures and the covariance of the intrinsics.
  double sum_sq = 0.0;
  for (size_t v = 0; v < views.size(); ++v) {
    ViewResidual& out = summary.views[v];
    out.camera_from_grid = PoseFromParams(poses[v]);
    if (!active[v]) continue;
    double view_sq = 0.0;
    for (size_t i = 0; i < views[v].corners.size(); ++i) {
      if (!inlier[v][i]) continue;
      const BoardCorner& c = views[v].corners[i];
      const double r = (Project(k, d, poses[v], c.point_in_grid) - c.pixel).norm();
      view_sq += r * r;
      out.max_px = std::max(out.max_px, r);
      ++out.used;
    }
    out.rms_px = std::sqrt(view_sq / out.used);
    sum_sq += view_sq;
    summary.corners_used += out.used;
    summary.outlier_corners += out.corners - out.used;
    ++summary.views_used;
  }
  summary.rms_px = std::sqrt(sum_sq / summary.corners_used);
  {
    ceres::Problem problem;
    build(&problem);
    const bool distortion_fixed = options.model == DistortionModel::kNone;
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.null_space_rank = -1;  // A weak direction gets a large sigma, not an error.
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> blocks = {{k.data(), k.data()}};
    if (!distortion_fixed) blocks.emplace_back(d.data(), d.data());
    if (covariance.Compute(blocks, &problem)) {
      const int n = 2 * summary.corners_used, p = 4 + 5 + 6 * summary.views_used;
      const double scale = n > p ? sum_sq / (n - p) : 1.0;  // Residual variance per component.
      double ck[16], cd[25];
      covariance.GetCovarianceBlock(k.data(), k.data(), ck);
      for (int i = 0; i < 4; ++i) summary.stddev[i] = std::sqrt(std::max(0.0, ck[i * 4 + i] * scale));
      if (!distortion_fixed) {
        covariance.GetCovarianceBlock(d.data(), d.data(), cd);
        for (int i = 0; i < 5; ++i) summary.stddev[4 + i] = std::sqrt(std::max(0.0, cd[i * 5 + i] * scale));
      }
    }
  }
  CameraModel& camera = summary.camera;
  camera.name = options.camera_name;
  camera.width = width;
  camera.height = height;
  camera.fx = k[0];
  camera.fy = k[1];
  camera.cx = k[2];
  camera.cy = k[3];
  for (int i = 0; i < 5; ++i) camera.distortion[i] = d[i];
  summary.status = CalibrationStatus::kConverged;
  return summary;
}

StabilitySummary LeaveOutStability(const std::vector<BoardView>& views, const CameraCalibrationSummary& full,
                                   const CameraCalibrationOptions& options, int leave_out, int subsets,
                                   std::mt19937* rng) {
  StabilitySummary out;
  std::vector<size_t> usable;
  for (size_t v = 0; v < views.size() && v < full.views.size(); ++v) {
    if (!full.views[v].rejected) usable.push_back(v);
  }
  if (full.status != CalibrationStatus::kConverged || static_cast<int>(usable.size()) <= leave_out + 3)
    return out;
  std::vector<std::vector<size_t>> left_out;
  for (size_t start = 0; start + leave_out <= usable.size(); start += leave_out) {
    left_out.emplace_back(usable.begin() + start, usable.begin() + start + leave_out);
  }
  for (int k = 0; k < subsets; ++k) {
    std::vector<size_t> shuffled = usable;
    std::shuffle(shuffled.begin(), shuffled.end(), *rng);
    left_out.emplace_back(shuffled.begin(), shuffled.begin() + leave_out);
  }
  const std::array<double, 4> reference = {full.camera.fx, full.camera.fy, full.camera.cx, full.camera.cy};
  std::array<double, 4> sum_sq{};
  for (const std::vector<size_t>& drop : left_out) {
    std::vector<BoardView> kept;
    for (size_t v : usable) {
      if (std::find(drop.begin(), drop.end(), v) == drop.end()) kept.push_back(views[v]);
    }
    const CameraCalibrationSummary s = CalibrateCamera(kept, options);
    if (s.status != CalibrationStatus::kConverged) continue;
    ++out.subsets;
    const std::array<double, 4> value = {s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy};
    for (int i = 0; i < 4; ++i) {
      const double change = std::abs(value[i] - reference[i]);
      out.max_change_px[i] = std::max(out.max_change_px[i], change);
      sum_sq[i] += change * change;
    }
  }
  for (int i = 0; i < 4; ++i)
    out.rms_change_px[i] = out.subsets > 0 ? std::sqrt(sum_sq[i] / out.subsets) : 0.0;
  return out;
}

}  // namespace twintag::calib
