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
constexpr double kFunctionTolerance = 1e-5;
constexpr double kParameterTolerance = 1e-5;
// Tone curves of real cameras (sRGB is about 0.45 over most of its range).
constexpr double kMinGamma = 0.4;
constexpr double kMaxGamma = 2.5;

// The pattern in tag cells: u right, v down (bitmap rows), origin at the
// centre. Beyond the bitmap the outermost cell's value continues.
struct Pattern {
  int cells = 0;
  std::array<std::array<double, kMaxCells>, kMaxCells> white{};  // [row][column], 1 white.
};

constexpr double kInvSqrtTwoPi = 0.3989422804014327;

Pattern MakePattern(const std::vector<uint8_t>& bitmap, int total_width) {
  Pattern pattern;
  pattern.cells = total_width;
  for (int r = 0; r < total_width; ++r) {
    for (int c = 0; c < total_width; ++c) pattern.white[r][c] = bitmap[r * total_width + c] > 127 ? 1.0 : 0.0;
  }
  return pattern;
}

// Membership of the `cells` columns (or rows) for a coordinate `u` in cells
// under a Gaussian of `sigma` cells (differences of the blurred steps at the
// cell boundaries), with its derivatives in u and sigma. Only the cells within
// kFlatBeyondSigmas of u can be non-zero; they are [*first, *last].
struct Memberships {
  std::array<double, kMaxCells> value{}, d_u{}, d_sigma{};
  int first = 0, last = 0;

  Memberships(double u, double sigma, int cells) {
    const double half = 0.5 * cells;
    const double at = u + half;  // In cells from the bitmap's left edge.
    const double reach = kFlatBeyondSigmas * sigma;
    first = std::clamp(static_cast<int>(std::floor(at - reach)), 0, cells - 1);
    last = std::clamp(static_cast<int>(std::floor(at + reach)), 0, cells - 1);
    // Share right of the left boundary of the current cell, and its derivatives.
    double previous = 1.0, previous_du = 0.0, previous_ds = 0.0;
    for (int i = first; i <= last; ++i) {
      double step = 0.0, step_du = 0.0, step_ds = 0.0;  // Of the cell's right boundary.
      if (i < cells - 1) {
        const double z = (u - (-half + i + 1)) / sigma;
        if (z > kFlatBeyondSigmas) {
          step = 1.0;
        } else if (z >= -kFlatBeyondSigmas) {
          step = 0.5 * (1.0 + std::erf(z * M_SQRT1_2));
          const double density = kInvSqrtTwoPi * std::exp(-0.5 * z * z);
          step_du = density / sigma;
          step_ds = -density * z / sigma;
        }
      }
      value[i] = previous - step;
      d_u[i] = previous_du - step_du;
      d_sigma[i] = previous_ds - step_ds;
      previous = step;
      previous_du = step_du;
      previous_ds = step_ds;
    }
  }
};

struct Sample {
  Eigen::Vector2d normalised;  // (pixel - centre) / scale.
  double value;
};

// Where a pixel falls in the tag (u, v in cells) and the blur there along u
// and v (su, sv in cells): `g` is tag_from_pixel, a homography on normalised
// pixels with its last entry fixed at 1.
template <typename T>
std::array<T, 4> PixelGeometry(const Sample& sample, double scale, const T* g, const T& blur_px) {
  const double x = sample.normalised.x(), y = sample.normalised.y();
  const T w = g[6] * x + g[7] * y + T(1.0);
  const T u = (g[0] * x + g[1] * y + g[2]) / w;
  const T v = (g[3] * x + g[4] * y + g[5]) / w;
  // Cells per pixel along the gradients of u and v: the blur in cells.
  const T du_dx = (g[0] - u * g[6]) / w, du_dy = (g[1] - u * g[7]) / w;
  const T dv_dx = (g[3] - v * g[6]) / w, dv_dy = (g[4] - v * g[7]) / w;
  return {u, v, blur_px * sqrt(du_dx * du_dx + du_dy * du_dy) / scale,
          blur_px * sqrt(dv_dx * dv_dx + dv_dy * dv_dy) / scale};
}

constexpr int kHomography = 8, kLevels = 4, kUnknowns = kHomography + kLevels + 2;

// One pixel's residual: its gray value against the blurred pattern at its tag
// coordinates; levels are dark, light and the light ramp across the tag.
// With `jacobian`, also d residual / d (g[8], levels[4], blur, gamma): the
// pattern part analytically (it holds every erf), the geometry by Jets.
double PixelResidual(const Pattern& pattern, const Sample& sample, double scale, double clip, const double* g,
                     const double* levels, double blur_px, double gamma, double* jacobian) {
  using GeometryJet = ceres::Jet<double, kHomography + 1>;
  std::array<double, 4> at;  // u, v, su, sv.
  std::array<GeometryJet, 4> geometry;
  if (jacobian != nullptr) {
    std::array<GeometryJet, kHomography> gj;
    for (int k = 0; k < kHomography; ++k) gj[k] = GeometryJet(g[k], k);
    geometry = PixelGeometry(sample, scale, gj.data(), GeometryJet(blur_px, kHomography));
    for (int k = 0; k < 4; ++k) at[k] = geometry[k].a;
  } else {
    at = PixelGeometry(sample, scale, g, blur_px);
  }
  const Memberships column(at[0], at[2], pattern.cells), row(at[1], at[3], pattern.cells);
  double albedo = 0.0, d_u = 0.0, d_su = 0.0, d_v = 0.0, d_sv = 0.0;
  for (int j = row.first; j <= row.last; ++j) {
    double across = 0.0, across_du = 0.0, across_ds = 0.0;
    for (int i = column.first; i <= column.last; ++i) {
      if (pattern.white[j][i] == 0.0) continue;
      across += column.value[i];
      across_du += column.d_u[i];
      across_ds += column.d_sigma[i];
    }
    albedo += row.value[j] * across;
    d_u += row.value[j] * across_du;
    d_su += row.value[j] * across_ds;
    d_v += row.d_u[j] * across;
    d_sv += row.d_sigma[j] * across;
  }
  // The sensor's tone curve: blur acts on light, the image stores a curve of it.
  const bool lit_at_all = albedo > 1e-9;
  const double shaped = lit_at_all ? std::pow(albedo, gamma) : 0.0;
  // Light falling unevenly across the tag (a face lit from above): a linear
  // ramp of illumination in tag cells.
  const double lit = 1.0 + levels[2] * at[0] + levels[3] * at[1];
  const double base = levels[0] + (levels[1] - levels[0]) * shaped;
  const double predicted = lit * base;
  // A clipped pixel only says the light was at least the clip level.
  const bool clipped = predicted > clip;
  if (jacobian != nullptr) {
    std::fill(jacobian, jacobian + kUnknowns, 0.0);
    if (!clipped) {
      const double contrast = levels[1] - levels[0];
      const double d_shaped = lit_at_all ? gamma * shaped / albedo : 0.0;  // d shaped / d albedo
      const double k = lit * contrast * d_shaped;
      // d predicted / d (u, v, su, sv).
      const std::array<double, 4> d_at{levels[2] * base + k * d_u, levels[3] * base + k * d_v, k * d_su,
                                       k * d_sv};
      for (int a = 0; a < 4; ++a) {
        for (int q = 0; q <= kHomography; ++q) {
          const int column_index = q < kHomography ? q : kHomography + kLevels;  // blur after the levels
          jacobian[column_index] -= d_at[a] * geometry[a].v[q];
        }
      }
      jacobian[kHomography + 0] = -lit * (1.0 - shaped);
      jacobian[kHomography + 1] = -lit * shaped;
      jacobian[kHomography + 2] = -at[0] * base;
      jacobian[kHomography + 3] = -at[1] * base;
      jacobian[kUnknowns - 1] = lit_at_all ? -lit * contrast * shaped * std::log(albedo) : 0.0;
    }
  }
  return sample.value - (clipped ? clip : predicted);
}

// A residual whose square is the Huber loss of `r`, and its slope: the robust
// loss per pixel inside one multi-pixel block (a block's loss would act on its
// sum).
double Huberised(double r, double delta, double* slope) {
  const double magnitude = std::abs(r);
  if (magnitude <= delta) {
    *slope = 1.0;
    return r;
  }
  const double root = std::sqrt(2.0 * delta * magnitude - delta * delta);
  *slope = delta / root;
  return r < 0.0 ? -root : root;
}

// Every pixel of the tag in one cost: with a thousand pixels of 14 unknowns,
// one residual block per pixel spends more in Ceres' bookkeeping than in the
// model.
class PatternCost : public ceres::CostFunction {
 public:
  PatternCost(const Pattern& pattern, std::vector<Sample> samples, double scale, double clip, double huber_dn)
      : pattern_(pattern), samples_(std::move(samples)), scale_(scale), clip_(clip), huber_dn_(huber_dn) {
    set_num_residuals(static_cast<int>(samples_.size()));
    *mutable_parameter_block_sizes() = {kHomography, kLevels, 1, 1};
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::array<double, kUnknowns> row;
    const std::array<int, 4> offsets{0, kHomography, kHomography + kLevels, kHomography + kLevels + 1};
    const std::array<int, 4> sizes{kHomography, kLevels, 1, 1};
    for (size_t r = 0; r < samples_.size(); ++r) {
      const double raw = PixelResidual(pattern_, samples_[r], scale_, clip_, parameters[0], parameters[1],
                                       parameters[2][0], parameters[3][0], jacobians ? row.data() : nullptr);
      double slope = 1.0;
      residuals[r] = Huberised(raw, huber_dn_, &slope);
      if (jacobians == nullptr) continue;
      for (int b = 0; b < 4; ++b) {
        if (jacobians[b] == nullptr) continue;  // A constant block.
        for (int k = 0; k < sizes[b]; ++k) jacobians[b][r * sizes[b] + k] = slope * row[offsets[b] + k];
      }
    }
    return true;
  }

 private:
  Pattern pattern_;
  std::vector<Sample> samples_;
  double scale_, clip_, huber_dn_;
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

// The detection in the fit's frame: pixels relative to the start's centre
// in cells (so the homography is well conditioned), and its tag-from-pixel
// homography.
struct NormalisedStart {
  std::array<Eigen::Vector2d, 4> corners_in_tag;
  Eigen::Vector2d centre;
  double scale = 1.0;  // Pixels per cell.
  Eigen::Matrix3d tag_from_pixel, pixel_from_tag;
};

std::optional<NormalisedStart> Normalise(const std::array<Eigen::Vector2d, 4>& start, int border_width) {
  double mean_edge = 0.0;
  for (int k = 0; k < 4; ++k) mean_edge += 0.25 * (start[(k + 1) % 4] - start[k]).norm();
  NormalisedStart n;
  const double b = 0.5 * border_width;
  n.corners_in_tag = {{{-b, b}, {b, b}, {b, -b}, {-b, -b}}};
  n.centre = 0.25 * (start[0] + start[1] + start[2] + start[3]);
  n.scale = mean_edge / border_width;
  std::array<Eigen::Vector2d, 4> normalised;
  for (int k = 0; k < 4; ++k) normalised[k] = (start[k] - n.centre) / n.scale;
  const auto tag_from_pixel = HomographyFromFour(normalised, n.corners_in_tag);
  const auto pixel_from_tag = HomographyFromFour(n.corners_in_tag, normalised);
  if (!tag_from_pixel || !pixel_from_tag) return std::nullopt;
  n.tag_from_pixel = *tag_from_pixel;
  n.pixel_from_tag = *pixel_from_tag;
  return n;
}

struct PatternSamples {
  std::vector<Sample> samples;
  double dark_sum = 0.0, light_sum = 0.0;
  int dark_count = 0, light_count = 0;
};

// The pixels whose centres fall inside the pattern, and the dark and light
// levels of its cells as the start.
PatternSamples SamplePattern(const uint8_t* gray, int width, int height, int stride, const Pattern& pattern,
                             int total_width, const NormalisedStart& n, const TemplateFitOptions& options) {
  const double limit = 0.5 * total_width - kRingUsedCells;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-limit, -limit), Eigen::Vector2d(limit, -limit),
                                   Eigen::Vector2d(limit, limit), Eigen::Vector2d(-limit, limit)}) {
    const Eigen::Vector2d p = Apply(n.pixel_from_tag, c) * n.scale + n.centre;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x()))),
            x1 = std::min(width - 1, static_cast<int>(std::ceil(hi.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y()))),
            y1 = std::min(height - 1, static_cast<int>(std::ceil(hi.y())));
  PatternSamples out;
  // A large tag is sampled on a coarser grid of pixels: its corners are
  // already over-determined, and the cost grows with the pixels.
  const double area = static_cast<double>(x1 - x0 + 1) * (y1 - y0 + 1);
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / options.max_pixels))));
  for (int y = y0; y <= y1; y += step) {
    for (int x = x0; x <= x1; x += step) {
      const Eigen::Vector2d p = (Eigen::Vector2d(x, y) - n.centre) / n.scale;
      const Eigen::Vector2d t = Apply(n.tag_from_pixel, p);
      if (!(std::abs(t.x()) <= limit && std::abs(t.y()) <= limit)) continue;
      const double value = gray[static_cast<long>(y) * stride + x];
      out.samples.push_back({p, value});
      if (value >= options.clip_dn) continue;  // Not a level.
      // Cell centres only (a third of a cell from any edge) for the start levels.
      const double fu = t.x() + 0.5 * total_width, fv = t.y() + 0.5 * total_width;
      const double cu = fu - std::floor(fu), cv = fv - std::floor(fv);
      if (cu < 0.33 || cu > 0.67 || cv < 0.33 || cv > 0.67) continue;
      const int col = std::clamp(static_cast<int>(std::floor(fu)), 0, total_width - 1);
      const int row = std::clamp(static_cast<int>(std::floor(fv)), 0, total_width - 1);
      if (pattern.white[row][col] != 0.0) {
        out.light_sum += value;
        ++out.light_count;
      } else {
        out.dark_sum += value;
        ++out.dark_count;
      }
    }
  }
  return out;
}

// The fit's unknowns: the homography (8), dark and light levels with a
// linear ramp (4), the blur and the tone curve's exponent.
struct PatternParameters {
  std::array<double, 8> g;
  std::array<double, 4> levels;
  double blur_px = kStartBlurPx;
  double gamma = 1.0;
};

ceres::Solver::Summary SolvePattern(const Pattern& pattern, const std::vector<Sample>& samples, double scale,
                                    double contrast0, const TemplateFitOptions& options,
                                    PatternParameters* p) {
  ceres::Problem problem;
  problem.AddResidualBlock(
      new PatternCost(pattern, samples, scale, options.clip_dn, kHuberShareOfContrast * contrast0), nullptr,
      p->g.data(), p->levels.data(), &p->blur_px, &p->gamma);
  problem.SetParameterLowerBound(&p->blur_px, 0, kMinBlurPx);
  if (options.fit_gamma) {
    problem.SetParameterLowerBound(&p->gamma, 0, kMinGamma);
    problem.SetParameterUpperBound(&p->gamma, 0, kMaxGamma);
  } else {
    problem.SetParameterBlockConstant(&p->gamma);
  }
  problem.SetParameterUpperBound(&p->blur_px, 0, options.max_blur_px + 1.0);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  // The start is a few tenths of a pixel off; a step of 1e-5 in the
  // normalised homography moves a corner by under 1e-3 px.
  solver_options.function_tolerance = kFunctionTolerance;
  solver_options.parameter_tolerance = kParameterTolerance;
  ceres::Solver::Summary solve;
  ceres::Solve(solver_options, &problem, &solve);
  return solve;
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
  double shortest = 1e300;
  for (int k = 0; k < 4; ++k) shortest = std::min(shortest, (start[(k + 1) % 4] - start[k]).norm());
  if (!(shortest >= options.min_edge_px)) return summary;  // kOutOfRange.
  const Pattern pattern = MakePattern(bitmap, total_width);
  const std::optional<NormalisedStart> n = Normalise(start, border_width);
  if (!n) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  const PatternSamples sampled =
      SamplePattern(gray, width, height, stride, pattern, total_width, *n, options);
  summary.pixels = static_cast<int>(sampled.samples.size());
  if (summary.pixels < kMinPixels || sampled.dark_count == 0 || sampled.light_count == 0) {
    summary.status = TemplateFitStatus::kTooFewPixels;
    return summary;
  }
  const Eigen::Matrix3d& h = n->tag_from_pixel;
  PatternParameters p;
  p.g = {h(0, 0), h(0, 1), h(0, 2), h(1, 0), h(1, 1), h(1, 2), h(2, 0), h(2, 1)};
  p.levels = {sampled.dark_sum / sampled.dark_count, sampled.light_sum / sampled.light_count, 0.0, 0.0};
  const double contrast0 = p.levels[1] - p.levels[0];
  if (!(contrast0 >= options.min_contrast_dn)) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  const ceres::Solver::Summary solve =
      SolvePattern(pattern, sampled.samples, n->scale, contrast0, options, &p);
  summary.iterations = static_cast<int>(solve.iterations.size());
  if (!solve.IsSolutionUsable()) {
    summary.status = TemplateFitStatus::kNoConvergence;
    return summary;
  }

  Eigen::Matrix3d tag_from_pixel;
  tag_from_pixel << p.g[0], p.g[1], p.g[2], p.g[3], p.g[4], p.g[5], p.g[6], p.g[7], 1.0;
  const Eigen::Matrix3d pixel_from_tag = tag_from_pixel.inverse();
  std::array<Eigen::Vector2d, 4> fitted;
  for (int k = 0; k < 4; ++k) {
    fitted[k] = Apply(pixel_from_tag, n->corners_in_tag[k]) * n->scale + n->centre;
    summary.max_shift_px = std::max(summary.max_shift_px, (fitted[k] - start[k]).norm());
  }
  summary.dark_dn = p.levels[0];
  summary.light_dn = p.levels[1];
  summary.blur_px = p.blur_px;
  summary.gamma = p.gamma;
  // Huber keeps the cost from being 0.5 * sum of squares; recompute plainly.
  double sum_sq = 0.0;
  for (const Sample& sample : sampled.samples) {
    const double r = PixelResidual(pattern, sample, n->scale, options.clip_dn, p.g.data(), p.levels.data(),
                                   p.blur_px, p.gamma, nullptr);
    sum_sq += r * r;
  }
  summary.rms_dn = std::sqrt(sum_sq / static_cast<double>(sampled.samples.size()));
  const double contrast = p.levels[1] - p.levels[0];
  const bool finite =
      std::all_of(fitted.begin(), fitted.end(), [](const Eigen::Vector2d& q) { return q.allFinite(); });
  if (!finite || !(contrast >= options.min_contrast_dn) || !(p.blur_px <= options.max_blur_px) ||
      !(summary.rms_dn <= options.max_rms_share * contrast0) ||
      !(summary.max_shift_px <= options.max_shift_px)) {
    summary.status = TemplateFitStatus::kRejected;
    return summary;
  }
  summary.status = TemplateFitStatus::kFitted;
  *corners_px = fitted;
  return summary;
}

ceres::CostFunction* CreatePatternCostForTest(const std::vector<uint8_t>& bitmap, int total_width,
                                              const std::vector<Eigen::Vector3d>& samples, double scale,
                                              double clip_dn, double huber_dn) {
  const Pattern pattern = MakePattern(bitmap, total_width);
  std::vector<Sample> pixels;
  pixels.reserve(samples.size());
  for (const Eigen::Vector3d& s : samples) pixels.push_back({s.head<2>(), s.z()});
  return new PatternCost(pattern, pixels, scale, clip_dn, huber_dn);
}

}  // namespace twintag::tagdb
