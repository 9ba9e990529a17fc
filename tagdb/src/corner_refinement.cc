#include "twintag/tagdb/corner_refinement.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace twintag::tagdb {

std::string CornerRefinementOptions::Check() const {
  if (iterations < 1 || iterations > 10) return "iterations must be in [1, 10]";
  if (!(min_edge_px >= 4.0)) return "min_edge_px must be >= 4";
  if (!(corner_margin >= 0.0 && corner_margin < 0.5)) return "corner_margin must be in [0, 0.5)";
  if (!(sample_step_px >= 0.25)) return "sample_step_px must be >= 0.25";
  if (!(min_contrast_dn > 0.0)) return "min_contrast_dn must be > 0";
  if (!(max_shift_px > 0.0)) return "max_shift_px must be > 0";
  if (bits_across < 3) return "bits_across must be >= 3";
  if (border_cells < 1 || 2 * border_cells >= bits_across)
    return "border_cells must be in [1, bits_across / 2)";
  return "";
}

namespace {

constexpr double kProfileStepPx = 0.25;
constexpr int kMinPointsPerEdge = 5;
constexpr double kOutlierFactor = 3.0;  // Times the median residual.
constexpr double kMinOutlierPx = 0.3;
// A light plateau above this may be clipped (noise pulls clipped samples a
// few DN below 255); clipping hides the light level the area needs, so such
// profiles are skipped and a wholly clipped tag keeps the library's corners.
constexpr double kSaturatedDn = 240.0;

class Image {
 public:
  Image(const uint8_t* gray, int width, int height, int stride)
      : gray_(gray), width_(width), height_(height), stride_(stride) {}
  // Bilinear; nullopt outside the image.
  std::optional<double> At(const Eigen::Vector2d& p) const {
    if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() < width_ - 1 && p.y() < height_ - 1)) return std::nullopt;
    const int x = static_cast<int>(p.x()), y = static_cast<int>(p.y());
    const double fx = p.x() - x, fy = p.y() - y;
    const uint8_t* row = gray_ + static_cast<long>(y) * stride_ + x;
    const double top = row[0] + fx * (row[1] - row[0]);
    const double bottom = row[stride_] + fx * (row[stride_ + 1] - row[stride_]);
    return top + fy * (bottom - top);
  }

 private:
  const uint8_t* gray_;
  int width_, height_, stride_;
};

struct Line {
  Eigen::Vector2d point, direction;
};

// The edge's offset along `outward` from the area under the profile across
// it, normalised between the dark (inside) and light (outside) plateaus: for a
// step at e the area over [-r, r] is r - e. Unlike a mid-level crossing this
// is unbiased for pixel-integrated, blurred edges (any symmetric blur).
std::optional<double> EdgeOffset(const Image& image, const Eigen::Vector2d& at,
                                 const Eigen::Vector2d& outward, double half_width_px, double min_contrast) {
  const int n = static_cast<int>(std::floor(half_width_px / kProfileStepPx));
  std::vector<double> profile(2 * n + 1);
  for (int i = -n; i <= n; ++i) {
    const auto v = image.At(at + (i * kProfileStepPx) * outward);
    if (!v) return std::nullopt;
    profile[i + n] = *v;
  }
  const int plateau = std::max(1, static_cast<int>(std::round(0.75 / kProfileStepPx)));
  double dark = 0.0, light = 0.0;
  for (int i = 0; i < plateau; ++i) {
    dark += profile[i];
    light += profile[2 * n - i];
  }
  dark /= plateau;
  light /= plateau;
  if (light - dark < min_contrast) return std::nullopt;
  const double r = n * kProfileStepPx;
  if (light >= kSaturatedDn) return std::nullopt;
  double area = 0.0;
  for (int i = 0; i < 2 * n; ++i) area += 0.5 * (profile[i] + profile[i + 1]) - dark;
  area *= kProfileStepPx / (light - dark);
  const double e = r - area;
  // Too near a plateau the window no longer holds the whole transition.
  if (!(std::abs(e) < r - 0.75)) return std::nullopt;
  return e;
}

// Total least squares with one round of outlier rejection.
std::optional<Line> FitLine(std::vector<Eigen::Vector2d> points, double* rms) {
  for (int round = 0; round < 2; ++round) {
    if (static_cast<int>(points.size()) < kMinPointsPerEdge) return std::nullopt;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    const Line line{mean, solver.eigenvectors().col(1)};
    const Eigen::Vector2d normal(-line.direction.y(), line.direction.x());
    std::vector<double> residuals;
    residuals.reserve(points.size());
    for (const auto& p : points) residuals.push_back(std::abs(normal.dot(p - mean)));
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(kMinOutlierPx, kOutlierFactor * sorted[sorted.size() / 2]);
    std::vector<Eigen::Vector2d> kept;
    double sum_sq = 0.0;
    for (size_t i = 0; i < points.size(); ++i) {
      if (residuals[i] <= limit) {
        kept.push_back(points[i]);
        sum_sq += residuals[i] * residuals[i];
      }
    }
    if (round == 1 || kept.size() == points.size()) {
      *rms = std::sqrt(sum_sq / static_cast<double>(kept.size()));
      return line;
    }
    points = std::move(kept);
  }
  return std::nullopt;
}

std::optional<Eigen::Vector2d> Intersect(const Line& a, const Line& b) {
  Eigen::Matrix2d m;
  m << a.direction, -b.direction;
  if (std::abs(m.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Vector2d t = m.partialPivLu().solve(b.point - a.point);
  return a.point + t[0] * a.direction;
}

}  // namespace

CornerRefinementSummary RefineTagCorners(const uint8_t* gray, int width, int height, int stride,
                                         const CameraModel& camera, const CornerRefinementOptions& options,
                                         std::array<Eigen::Vector2d, 4>* corners_px) {
  CornerRefinementSummary summary;
  const Image image(gray, width, height, stride);
  const IdealPixels ideal(camera);
  const std::array<Eigen::Vector2d, 4> start = *corners_px;
  std::array<Eigen::Vector2d, 4> corners = start;
  for (int k = 0; k < 4; ++k) {
    if ((corners[(k + 1) % 4] - corners[k]).norm() < options.min_edge_px) return summary;  // kTooSmall.
  }
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const Eigen::Vector2d centre = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
    std::array<Line, 4> lines;
    summary.edge_points = 0;
    double sum_sq = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d from = corners[k], to = corners[(k + 1) % 4];
      const double length = (to - from).norm();
      const Eigen::Vector2d along = (to - from) / length;
      Eigen::Vector2d outward(-along.y(), along.x());
      if (outward.dot(0.5 * (from + to) - centre) < 0.0) outward = -outward;
      // Inside the border stays within its black cells, outside within the
      // white ring.
      const double half_width = std::clamp(0.45 * options.border_cells * length / options.bits_across, 1.0,
                                           4.0 * options.border_cells);
      std::vector<Eigen::Vector2d> points;
      for (double t = options.corner_margin * length; t <= (1.0 - options.corner_margin) * length;
           t += options.sample_step_px) {
        const Eigen::Vector2d at = from + t * along;
        const auto s = EdgeOffset(image, at, outward, half_width, options.min_contrast_dn);
        if (!s) continue;
        if (const auto p = ideal.FromImage(at + *s * outward)) points.push_back(*p);
      }
      double rms = 0.0;
      const auto line = FitLine(points, &rms);
      if (!line) {
        summary.status = CornerRefinementStatus::kTooFewEdgePoints;
        return summary;
      }
      lines[k] = *line;
      summary.edge_points += static_cast<int>(points.size());
      sum_sq += rms * rms * static_cast<double>(points.size());
    }
    summary.line_rms_px = std::sqrt(sum_sq / std::max(1, summary.edge_points));
    for (int k = 0; k < 4; ++k) {
      const auto corner = Intersect(lines[(k + 3) % 4], lines[k]);
      if (!corner) {
        summary.status = CornerRefinementStatus::kRejected;
        return summary;
      }
      corners[k] = ideal.ToImage(*corner);
    }
  }
  for (int k = 0; k < 4; ++k)
    summary.max_shift_px = std::max(summary.max_shift_px, (corners[k] - start[k]).norm());
  if (!(summary.max_shift_px <= options.max_shift_px)) {
    summary.status = CornerRefinementStatus::kRejected;
    return summary;
  }
  summary.status = CornerRefinementStatus::kRefined;
  *corners_px = corners;
  return summary;
}

}  // namespace twintag::tagdb
