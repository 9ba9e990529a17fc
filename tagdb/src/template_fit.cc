#include "twintag/tagdb/template_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

namespace twintag::tagdb {

std::string TemplateFitOptions::Check() const {
  if (!(min_edge_px >= 4.0)) return "min_edge_px must be >= 4";
  if (!(preferred_below_px >= 0.0)) return "preferred_below_px must be >= 0";
  if (max_iterations < 1 || max_iterations > 200) return "max_iterations must be in [1, 200]";
  if (!(max_shift_px > 0.0)) return "max_shift_px must be > 0";
  if (!(min_contrast_dn > 0.0)) return "min_contrast_dn must be > 0";
  if (!(max_blur_px > 0.0)) return "max_blur_px must be > 0";
  if (!(max_rms_share > 0.0)) return "max_rms_share must be > 0";
  if (!(clip_dn > 0.0 && clip_dn <= 255.0)) return "clip_dn must be in (0, 255]";
  if (max_pixels < 100) return "max_pixels must be >= 100";
  return "";
}

namespace {

constexpr int kMaxCells = 12;           // tagStandard52h13 has 10; room to spare.
constexpr double kRingUsedCells = 0.5;  // Of the outermost cell ring, the inner half is fitted.
constexpr double kFlatBeyondSigmas = 5.0;
constexpr double kMinBlurPx = 0.15;
constexpr double kStartBlurPx = 0.8;
constexpr double kHuberShareOfContrast = 0.1;
constexpr int kMinPixels = 40;
// Tone curves of real cameras (sRGB is about 0.45 over most of its range).
constexpr double kMinGamma = 0.4;
constexpr double kMaxGamma = 2.5;

// The pattern in tag cells: u right, v down (bitmap rows), origin at the
// centre. Beyond the bitmap the outermost cell's value continues.
struct Pattern {
  int cells = 0;
  std::array<std::array<double, kMaxCells>, kMaxCells> white{};  // [row][column], 1 white.
};

// Membership of each of the `cells` columns (or rows) for a coordinate `u` in
// cells under a Gaussian of `sigma` cells: differences of the blurred steps.
template <typename T>
void Memberships(const T& u, const T& sigma, int cells, std::array<T, kMaxCells>* out) {
  const double half = 0.5 * cells;
  T previous = T(1.0);  // Share right of the left end of the current cell.
  for (int k = 1; k <= cells; ++k) {
    T step;  // Share right of boundary k.
    if (k == cells) {
      step = T(0.0);
    } else {
      const T z = (u - T(-half + k)) / sigma;
      if (z > T(kFlatBeyondSigmas)) {
        step = T(1.0);
      } else if (z < T(-kFlatBeyondSigmas)) {
        step = T(0.0);
      } else {
        step = T(0.5) * (T(1.0) + erf(z * T(M_SQRT1_2)));
      }
    }
    (*out)[k - 1] = previous - step;
    previous = step;
  }
}

// One pixel: its gray value against dark + (light - dark) * the blurred
// pattern at the pixel's tag coordinates. `tag_from_pixel` is a homography on
// normalised pixels ((px - centre) / scale), its last entry fixed at 1.
class PixelCost {
 public:
  PixelCost(const Pattern* pattern, const Eigen::Vector2d& normalised, double scale, double value,
            double clip)
      : pattern_(pattern),
        x_(normalised.x()),
        y_(normalised.y()),
        scale_(scale),
        value_(value),
        clip_(clip) {}

  template <typename T>
  bool operator()(const T* const g, const T* const levels, const T* const blur_px, const T* const gamma,
                  T* residual) const {
    const T w = g[6] * x_ + g[7] * y_ + T(1.0);
    const T u = (g[0] * x_ + g[1] * y_ + g[2]) / w;
    const T v = (g[3] * x_ + g[4] * y_ + g[5]) / w;
    // Cells per pixel along the gradients of u and v: the blur in cells.
    const T du_dx = (g[0] - u * g[6]) / w, du_dy = (g[1] - u * g[7]) / w;
    const T dv_dx = (g[3] - v * g[6]) / w, dv_dy = (g[4] - v * g[7]) / w;
    const T su = blur_px[0] * sqrt(du_dx * du_dx + du_dy * du_dy) / scale_;
    const T sv = blur_px[0] * sqrt(dv_dx * dv_dx + dv_dy * dv_dy) / scale_;
    std::array<T, kMaxCells> column, row;
    Memberships(u, su, pattern_->cells, &column);
    Memberships(v, sv, pattern_->cells, &row);
    T albedo(0.0);
    for (int j = 0; j < pattern_->cells; ++j) {
      T across(0.0);
      for (int i = 0; i < pattern_->cells; ++i) {
        if (pattern_->white[j][i] != 0.0) across += column[i];
      }
      albedo += row[j] * across;
    }
    // The sensor's tone curve: blur acts on light, the image stores a curve of it.
    const T shaped = albedo > T(1e-9) ? pow(albedo, gamma[0]) : T(0.0);
    // Light falling unevenly across the tag (a face lit from above): a
    // linear ramp of illumination in tag cells.
    const T lit = T(1.0) + levels[2] * u + levels[3] * v;
    const T predicted = lit * (levels[0] + (levels[1] - levels[0]) * shaped);
    // A clipped pixel only says the light was at least the clip level.
    residual[0] = predicted > T(clip_) ? T(value_) - T(clip_) : T(value_) - predicted;
    return true;
  }

  static ceres::CostFunction* Create(const Pattern* pattern, const Eigen::Vector2d& normalised, double scale,
                                     double value, double clip) {
    return new ceres::AutoDiffCostFunction<PixelCost, 1, 8, 4, 1, 1>(
        new PixelCost(pattern, normalised, scale, value, clip));
  }

 private:
  const Pattern* pattern_;
  double x_, y_, scale_, value_, clip_;
};

// The homography taking the four `from` points to `to` (h33 = 1).
std::optional<Eigen::Matrix3d> HomographyFromFour(const std::array<Eigen::Vector2d, 4>& from,
                                                  const std::array<Eigen::Vector2d, 4>& to) {
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = from[k].x(), y = from[k].y(), X = to[k].x(), Y = to[k].y();
    a.row(2 * k) << x, y, 1, 0, 0, 0, -X * x, -X * y;
    a.row(2 * k + 1) << 0, 0, 0, x, y, 1, -Y * x, -Y * y;
    b(2 * k) = X;
    b(2 * k + 1) = Y;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(a);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return m;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  return (h * p.homogeneous()).hnormalized();
}

}  // namespace

TemplateFitSummary FitTagTemplate(const uint8_t* gray, int width, int height, int stride,
                                  const std::vector<uint8_t>& bitmap, int total_width, int border_width,
                                  const TemplateFitOptions& options,
                                  std::array<Eigen::Vector2d, 4>* corners_px) {
  TemplateFitSummary summary;
  if (total_width < 3 || total_width > kMaxCells || border_width < 3 || border_width > total_width ||
      bitmap.size() != static_cast<size_t>(total_width) * total_width) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  const std::array<Eigen::Vector2d, 4> start = *corners_px;
  double shortest = 1e300, mean_edge = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double edge = (start[(k + 1) % 4] - start[k]).norm();
    shortest = std::min(shortest, edge);
    mean_edge += 0.25 * edge;
  }
  if (!(shortest >= options.min_edge_px)) return summary;  // kOutOfRange.

  Pattern pattern;
  pattern.cells = total_width;
  for (int r = 0; r < total_width; ++r) {
    for (int c = 0; c < total_width; ++c) pattern.white[r][c] = bitmap[r * total_width + c] > 127 ? 1.0 : 0.0;
  }
  const double b = 0.5 * border_width;
  const std::array<Eigen::Vector2d, 4> corners_in_tag{{{-b, b}, {b, b}, {b, -b}, {-b, -b}}};
  const Eigen::Vector2d centre = 0.25 * (start[0] + start[1] + start[2] + start[3]);
  const double scale = mean_edge / border_width;  // Pixels per cell.
  std::array<Eigen::Vector2d, 4> normalised;
  for (int k = 0; k < 4; ++k) normalised[k] = (start[k] - centre) / scale;
  const auto tag_from_pixel0 = HomographyFromFour(normalised, corners_in_tag);
  if (!tag_from_pixel0) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  const auto pixel_from_tag0 = HomographyFromFour(corners_in_tag, normalised);
  if (!pixel_from_tag0) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }

  // The pixels whose centres fall inside the pattern, and the dark and light
  // levels of its cells as the start.
  const double limit = 0.5 * total_width - kRingUsedCells;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-limit, -limit), Eigen::Vector2d(limit, -limit),
                                   Eigen::Vector2d(limit, limit), Eigen::Vector2d(-limit, limit)}) {
    const Eigen::Vector2d p = Apply(*pixel_from_tag0, c) * scale + centre;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x()))),
            x1 = std::min(width - 1, static_cast<int>(std::ceil(hi.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y()))),
            y1 = std::min(height - 1, static_cast<int>(std::ceil(hi.y())));
  struct Sample {
    Eigen::Vector2d normalised;
    double value;
  };
  std::vector<Sample> samples;
  double dark_sum = 0.0, light_sum = 0.0;
  int dark_count = 0, light_count = 0;
  // A large tag is sampled on a coarser grid of pixels: its corners are
  // already over-determined, and the cost grows with the pixels.
  const double area = static_cast<double>(x1 - x0 + 1) * (y1 - y0 + 1);
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / options.max_pixels))));
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const Eigen::Vector2d n = (Eigen::Vector2d(x, y) - centre) / scale;
      const Eigen::Vector2d t = Apply(*tag_from_pixel0, n);
      if (!(std::abs(t.x()) <= limit && std::abs(t.y()) <= limit)) continue;
      const double value = gray[static_cast<long>(y) * stride + x];
      samples.push_back({n, value});
      if (value >= options.clip_dn) continue;  // Not a level.
      // Cell centres only (a third of a cell from any edge) for the start levels.
      const double fu = t.x() + 0.5 * total_width, fv = t.y() + 0.5 * total_width;
      const double cu = fu - std::floor(fu), cv = fv - std::floor(fv);
      if (cu < 0.33 || cu > 0.67 || cv < 0.33 || cv > 0.67) continue;
      const int col = std::clamp(static_cast<int>(std::floor(fu)), 0, total_width - 1);
      const int row = std::clamp(static_cast<int>(std::floor(fv)), 0, total_width - 1);
      if (pattern.white[row][col] != 0.0) {
        light_sum += value;
        ++light_count;
      } else {
        dark_sum += value;
        ++dark_count;
      }
    }
  }
  summary.pixels = static_cast<int>(samples.size());
  if (summary.pixels < kMinPixels || dark_count == 0 || light_count == 0) {
    summary.status = TemplateFitStatus::kTooFewPixels;
    return summary;
  }

  std::array<double, 8> g;
  const Eigen::Matrix3d& h = *tag_from_pixel0;
  g = {h(0, 0), h(0, 1), h(0, 2), h(1, 0), h(1, 1), h(1, 2), h(2, 0), h(2, 1)};
  std::array<double, 4> levels{dark_sum / dark_count, light_sum / light_count, 0.0, 0.0};
  double blur_px = kStartBlurPx;
  double gamma = 1.0;
  const double contrast0 = levels[1] - levels[0];
  if (!(contrast0 >= options.min_contrast_dn)) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::HuberLoss loss(kHuberShareOfContrast * contrast0);
  for (const Sample& s : samples) {
    problem.AddResidualBlock(PixelCost::Create(&pattern, s.normalised, scale, s.value, options.clip_dn),
                             &loss, g.data(), levels.data(), &blur_px, &gamma);
  }
  problem.SetParameterLowerBound(&blur_px, 0, kMinBlurPx);
  if (options.fit_gamma) {
    problem.SetParameterLowerBound(&gamma, 0, kMinGamma);
    problem.SetParameterUpperBound(&gamma, 0, kMaxGamma);
  } else {
    problem.SetParameterBlockConstant(&gamma);
  }
  problem.SetParameterUpperBound(&blur_px, 0, options.max_blur_px + 1.0);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary solve;
  ceres::Solve(solver_options, &problem, &solve);
  summary.iterations = static_cast<int>(solve.iterations.size());
  if (!solve.IsSolutionUsable()) {
    summary.status = TemplateFitStatus::kNoConvergence;
    return summary;
  }

  Eigen::Matrix3d tag_from_pixel;
  tag_from_pixel << g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], 1.0;
  const Eigen::Matrix3d pixel_from_tag = tag_from_pixel.inverse();
  std::array<Eigen::Vector2d, 4> fitted;
  for (int k = 0; k < 4; ++k) {
    fitted[k] = Apply(pixel_from_tag, corners_in_tag[k]) * scale + centre;
    summary.max_shift_px = std::max(summary.max_shift_px, (fitted[k] - start[k]).norm());
  }
  summary.dark_dn = levels[0];
  summary.light_dn = levels[1];
  summary.blur_px = blur_px;
  summary.gamma = gamma;
  // Huber keeps the cost from being 0.5 * sum of squares; recompute plainly.
  double sum_sq = 0.0;
  for (const Sample& s : samples) {
    const PixelCost cost(&pattern, s.normalised, scale, s.value, options.clip_dn);
    double r = 0.0;
    cost(g.data(), levels.data(), &blur_px, &gamma, &r);
    sum_sq += r * r;
  }
  summary.rms_dn = std::sqrt(sum_sq / static_cast<double>(samples.size()));
  const double contrast = levels[1] - levels[0];
  const bool finite =
      std::all_of(fitted.begin(), fitted.end(), [](const Eigen::Vector2d& p) { return p.allFinite(); });
  if (!finite || !(contrast >= options.min_contrast_dn) || !(blur_px <= options.max_blur_px) ||
      !(summary.rms_dn <= options.max_rms_share * contrast0) ||
      !(summary.max_shift_px <= options.max_shift_px)) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  summary.status = TemplateFitStatus::kFitted;
  *corners_px = fitted;
  return summary;
}

}  // namespace twintag::tagdb
