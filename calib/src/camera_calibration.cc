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
  if (coverage_grid < 1 || coverage_grid > 64) return "coverage_grid must be in 1..64";
  if (!(min_coverage >= 0.0 && min_coverage <= 1.0)) return "min_coverage must be in [0, 1]";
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

// The calibration as a state: which views and corners are in, and the
// parameters (intrinsics k = fx, fy, cx, cy; distortion d; one pose per view).
class Calibration {
 public:
  Calibration(const std::vector<BoardView>& views, const CameraCalibrationOptions& options,
              CameraCalibrationSummary* summary)
      : views_(views),
        options_(options),
        summary_(summary),
        active_(views.size(), false),
        inlier_(views.size()) {}

  // Views with too few corners are rejected; false when fewer than kMinViews remain.
  bool SelectViews() {
    summary_->views.resize(views_.size());
    for (size_t v = 0; v < views_.size(); ++v) {
      summary_->views[v].file = views_[v].file;
      summary_->views[v].corners = static_cast<int>(views_[v].corners.size());
      inlier_[v].assign(views_[v].corners.size(), true);
      if (summary_->views[v].corners < options_.min_corners_per_view) {
        summary_->views[v].rejected = true;
        summary_->views[v].why = "only " + std::to_string(summary_->views[v].corners) + " corners";
      } else {
        active_[v] = true;
      }
    }
    if (ActiveViews() >= kMinViews && !views_.empty()) return true;
    Fail(CalibrationStatus::kTooFewViews, std::to_string(ActiveViews()) + " views with at least " +
                                              std::to_string(options_.min_corners_per_view) +
                                              " corners (need " + std::to_string(kMinViews) + ")");
    return false;
  }

  // The share of the image's cells the active views' corners fell in; false
  // (and why, naming the bare cells) below min_coverage.
  bool CheckCoverage() {
    const int n = options_.coverage_grid;
    const int width = views_.front().width, height = views_.front().height;
    std::vector<bool> hit(n * n, false);
    for (size_t v = 0; v < views_.size(); ++v) {
      if (!active_[v]) continue;
      for (const BoardCorner& c : views_[v].corners) {
        const int col = std::clamp(static_cast<int>(c.pixel.x() * n / std::max(1, width)), 0, n - 1);
        const int row = std::clamp(static_cast<int>(c.pixel.y() * n / std::max(1, height)), 0, n - 1);
        hit[row * n + col] = true;
      }
    }
    const int covered = static_cast<int>(std::count(hit.begin(), hit.end(), true));
    summary_->coverage = static_cast<double>(covered) / (n * n);
    if (summary_->coverage >= options_.min_coverage) return true;
    std::string bare;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        if (hit[row * n + col]) continue;
        bare += (bare.empty() ? "" : ", ") + std::string("x ") + std::to_string(col * width / n) + "-" +
                std::to_string((col + 1) * width / n) + " y " + std::to_string(row * height / n) + "-" +
                std::to_string((row + 1) * height / n);
      }
    }
    Fail(CalibrationStatus::kPoorCoverage,
         "the views' corners fall in " + std::to_string(covered) + " of the image's " +
             std::to_string(n * n) + " cells (need " +
             std::to_string(static_cast<int>(std::ceil(options_.min_coverage * n * n))) +
             "): the distortion would be extrapolated; add views with the board in the bare cells (" + bare +
             " px)");
    return false;
  }

  // OpenCV's closed form + LM for the start.
  bool StartFromOpenCv() {
    std::vector<std::vector<cv::Point3f>> object_points;
    std::vector<std::vector<cv::Point2f>> image_points;
    std::vector<size_t> cv_index;
    for (size_t v = 0; v < views_.size(); ++v) {
      if (!active_[v]) continue;
      object_points.emplace_back();
      image_points.emplace_back();
      for (const BoardCorner& c : views_[v].corners) {
        object_points.back().emplace_back(c.point_in_grid.x(), c.point_in_grid.y(), c.point_in_grid.z());
        image_points.back().emplace_back(c.pixel.x(), c.pixel.y());
      }
      cv_index.push_back(v);
    }
    int flags = 0;
    if (options_.model == DistortionModel::kRadTan4) flags |= cv::CALIB_FIX_K3;
    if (options_.model == DistortionModel::kNone) {
      flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    }
    cv::Mat k_cv, d_cv;
    std::vector<cv::Mat> rvecs, tvecs;
    try {
      cv::calibrateCamera(object_points, image_points, cv::Size(views_.front().width, views_.front().height),
                          k_cv, d_cv, rvecs, tvecs, flags);
    } catch (const cv::Exception& e) {
      Fail(CalibrationStatus::kFailed, std::string("OpenCV's initial calibration failed: ") + e.what());
      return false;
    }
    k_ = {k_cv.at<double>(0, 0), k_cv.at<double>(1, 1), k_cv.at<double>(0, 2), k_cv.at<double>(1, 2)};
    for (int i = 0; i < 5 && i < d_cv.cols * d_cv.rows; ++i) d_[i] = d_cv.at<double>(i);
    if (options_.model == DistortionModel::kRadTan4) d_[4] = 0.0;
    if (options_.model == DistortionModel::kNone) d_.fill(0.0);
    poses_.assign(views_.size(), std::array<double, 6>{0, 0, 0, 0, 0, 1});
    for (size_t i = 0; i < cv_index.size(); ++i) {
      for (int j = 0; j < 3; ++j) {
        poses_[cv_index[i]][j] = rvecs[i].at<double>(j);
        poses_[cv_index[i]][3 + j] = tvecs[i].at<double>(j);
      }
    }
    return true;
  }

  // Rounds of bundle adjustment and rejection until nothing changes.
  bool Refine() {
    for (int round = 0; round < options_.max_rounds; ++round) {
      ceres::Problem problem;
      Build(&problem);
      ceres::Solver::Options solver;
      solver.linear_solver_type = ceres::SPARSE_SCHUR;
      solver.max_num_iterations = 100;
      solver.function_tolerance = 1e-12;
      solver.parameter_tolerance = 1e-12;
      ceres::Solver::Summary last;
      ceres::Solve(solver, &problem, &last);
      if (!last.IsSolutionUsable()) {
        Fail(CalibrationStatus::kFailed, "the bundle adjustment failed: " + last.message);
        return false;
      }
      const bool changed = RejectOutliers();
      if (ActiveViews() < kMinViews) {
        Fail(CalibrationStatus::kTooFewViews, "fewer than 3 views left after outlier rejection");
        return false;
      }
      if (!changed) break;
    }
    return true;
  }

  // Per-view and overall residuals, the intrinsics' standard deviations and
  // the camera model.
  void Finish() {
    double sum_sq = 0.0;
    for (size_t v = 0; v < views_.size(); ++v) {
      ViewResidual& out = summary_->views[v];
      out.camera_from_grid = PoseFromParams(poses_[v]);
      if (!active_[v]) continue;
      double view_sq = 0.0;
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        if (!inlier_[v][i]) continue;
        const double r = Residual(v, i);
        view_sq += r * r;
        out.max_px = std::max(out.max_px, r);
        ++out.used;
      }
      out.rms_px = std::sqrt(view_sq / out.used);
      sum_sq += view_sq;
      summary_->corners_used += out.used;
      summary_->outlier_corners += out.corners - out.used;
      ++summary_->views_used;
    }
    summary_->rms_px = std::sqrt(sum_sq / summary_->corners_used);
    ComputeStddev(sum_sq);
    CameraModel& camera = summary_->camera;
    camera.name = options_.camera_name;
    camera.width = views_.front().width;
    camera.height = views_.front().height;
    camera.fx = k_[0];
    camera.fy = k_[1];
    camera.cx = k_[2];
    camera.cy = k_[3];
    for (int i = 0; i < 5; ++i) camera.distortion[i] = d_[i];
    summary_->status = CalibrationStatus::kConverged;
  }

 private:
  int ActiveViews() const { return static_cast<int>(std::count(active_.begin(), active_.end(), true)); }

  void Fail(CalibrationStatus status, const std::string& message) {
    summary_->status = status;
    summary_->message = message;
  }

  double Residual(size_t v, size_t i) const {
    const BoardCorner& c = views_[v].corners[i];
    return (Project(k_, d_, poses_[v], c.point_in_grid) - c.pixel).norm();
  }

  // Every inlier corner of every active view; the model's fixed coefficients.
  void Build(ceres::Problem* problem) {
    for (size_t v = 0; v < views_.size(); ++v) {
      if (!active_[v]) continue;
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        if (!inlier_[v][i]) continue;
        const BoardCorner& c = views_[v].corners[i];
        problem->AddResidualBlock(GridCornerCost::Create(c.pixel, c.point_in_grid), nullptr, k_.data(),
                                  d_.data(), poses_[v].data());
      }
    }
    if (options_.model == DistortionModel::kNone) {
      problem->SetParameterBlockConstant(d_.data());
    } else if (options_.model == DistortionModel::kRadTan4) {
      problem->SetManifold(d_.data(), new ceres::SubsetManifold(5, {4}));
    }
  }

  // Robust scale of the residuals, then corner outliers everywhere; of the
  // views that fail, only the worst is rejected per round (one wrong view
  // skews the others' residuals). True if anything changed.
  bool RejectOutliers() {
    std::vector<double> abs_components;
    for (size_t v = 0; v < views_.size(); ++v) {
      if (!active_[v]) continue;
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        if (!inlier_[v][i]) continue;
        const BoardCorner& c = views_[v].corners[i];
        const Eigen::Vector2d r = Project(k_, d_, poses_[v], c.point_in_grid) - c.pixel;
        abs_components.push_back(std::abs(r.x()));
        abs_components.push_back(std::abs(r.y()));
      }
    }
    std::nth_element(abs_components.begin(), abs_components.begin() + abs_components.size() / 2,
                     abs_components.end());
    const double sigma = 1.4826 * abs_components[abs_components.size() / 2];
    const double limit = std::max(options_.min_outlier_px, options_.outlier_sigmas * sigma);
    bool changed = false;
    size_t worst = views_.size();
    double worst_rms = 0.0;
    std::string worst_why;
    for (size_t v = 0; v < views_.size(); ++v) {
      if (!active_[v]) continue;
      int used = 0;
      double sum_sq = 0.0;
      for (size_t i = 0; i < views_[v].corners.size(); ++i) {
        const double r = Residual(v, i);
        const bool keep = r <= limit;
        changed |= keep != inlier_[v][i];
        inlier_[v][i] = keep;
        if (keep) {
          ++used;
          sum_sq += r * r;
        }
      }
      const double rms = used > 0 ? std::sqrt(sum_sq / used) : 1e9;
      const bool fails = used < options_.min_corners_per_view || rms > options_.max_view_rms_px;
      // Rank failing views by how much of them is lost, then by rms.
      const double badness = (1.0 - static_cast<double>(used) / summary_->views[v].corners) * 1e3 + rms;
      if (fails && badness > worst_rms) {
        worst = v;
        worst_rms = badness;
        char why[160];
        std::snprintf(why, sizeof(why), "%d of %d corners within %.2f px, rms %.3f px", used,
                      summary_->views[v].corners, limit, rms);
        worst_why = why;
      }
    }
    if (worst < views_.size()) {
      active_[worst] = false;
      changed = true;
      summary_->views[worst].rejected = true;
      summary_->views[worst].why = worst_why;
      for (size_t v = 0; v < views_.size(); ++v) inlier_[v].assign(views_[v].corners.size(), true);
    }
    return changed;
  }

  void ComputeStddev(double sum_sq) {
    ceres::Problem problem;
    Build(&problem);
    const bool distortion_fixed = options_.model == DistortionModel::kNone;
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.null_space_rank = -1;  // A weak direction gets a large sigma, not an error.
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> blocks = {{k_.data(), k_.data()}};
    if (!distortion_fixed) blocks.emplace_back(d_.data(), d_.data());
    if (!covariance.Compute(blocks, &problem)) return;
    const int n = 2 * summary_->corners_used, p = 4 + 5 + 6 * summary_->views_used;
    const double scale = n > p ? sum_sq / (n - p) : 1.0;  // Residual variance per component.
    double ck[16], cd[25];
    covariance.GetCovarianceBlock(k_.data(), k_.data(), ck);
    for (int i = 0; i < 4; ++i) summary_->stddev[i] = std::sqrt(std::max(0.0, ck[i * 4 + i] * scale));
    if (!distortion_fixed) {
      covariance.GetCovarianceBlock(d_.data(), d_.data(), cd);
      for (int i = 0; i < 5; ++i) summary_->stddev[4 + i] = std::sqrt(std::max(0.0, cd[i * 5 + i] * scale));
    }
  }

  const std::vector<BoardView>& views_;
  const CameraCalibrationOptions& options_;
  CameraCalibrationSummary* summary_;
  std::vector<bool> active_;
  std::vector<std::vector<bool>> inlier_;
  std::array<double, 4> k_{};
  std::array<double, 5> d_{};
  std::vector<std::array<double, 6>> poses_;
};

}  // namespace

CameraCalibrationSummary CalibrateCamera(const std::vector<BoardView>& views,
                                         const CameraCalibrationOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  CameraCalibrationSummary summary;
  Calibration calibration(views, options, &summary);
  if (calibration.SelectViews() && calibration.CheckCoverage() && calibration.StartFromOpenCv() &&
      calibration.Refine())
    calibration.Finish();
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
