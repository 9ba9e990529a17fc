#include "twintag/calib/x_junction.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace twintag::calib {

std::string XJunctionOptions::Check() const {
  if (!(radius_px >= 1.0)) return "radius_px must be >= 1";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(converged_px > 0.0)) return "converged_px must be > 0";
  if (!(max_shift_px > 0.0)) return "max_shift_px must be > 0";
  if (!(min_isotropy >= 0.0 && min_isotropy <= 1.0)) return "min_isotropy must be in [0, 1]";
  return "";
}

namespace {

// The window around the current estimate q: pixels within `reach` of the
// pixel nearest q, each with its Gaussian weight about q.
struct Window {
  const tagdb::GrayImage& image;
  Eigen::Vector2d q;
  int cx, cy, reach;
  double sigma;
  double Weight(int x, int y) const {
    const double dx = x - q.x(), dy = y - q.y();
    return std::exp(-(dx * dx + dy * dy) / (2.0 * sigma * sigma));
  }
  int At(int x, int y) const { return image.data()[y * image.width + x]; }
};

// The saddle point of a quadratic surface fitted (Gaussian-weighted) to the
// intensities; the fit itself smooths the noise.
XJunctionStatus SaddleStep(const Window& w, const XJunctionOptions&, Eigen::Vector2d* next, double*) {
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (int y = w.cy - w.reach; y <= w.cy + w.reach; ++y) {
    for (int x = w.cx - w.reach; x <= w.cx + w.reach; ++x) {
      const double dx = x - w.q.x(), dy = y - w.q.y();
      Eigen::Matrix<double, 6, 1> row;
      row << dx * dx, dx * dy, dy * dy, dx, dy, 1.0;
      const double weight = w.Weight(x, y);
      ata += weight * row * row.transpose();
      atb += weight * row * static_cast<double>(w.At(x, y));
    }
  }
  const Eigen::Matrix<double, 6, 1> c = ata.ldlt().solve(atb);
  Eigen::Matrix2d hessian;
  hessian << 2.0 * c[0], c[1], c[1], 2.0 * c[2];
  if (!(hessian.determinant() < 0.0)) return XJunctionStatus::kNoStructure;
  *next = w.q - hessian.inverse() * Eigen::Vector2d(c[3], c[4]);
  return XJunctionStatus::kRefined;
}

// The point every gradient in the window is perpendicular to (Foerstner).
XJunctionStatus GradientStep(const Window& w, const XJunctionOptions& options, Eigen::Vector2d* next,
                             double* isotropy) {
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (int y = w.cy - w.reach; y <= w.cy + w.reach; ++y) {
    for (int x = w.cx - w.reach; x <= w.cx + w.reach; ++x) {
      // Scharr's 3x3 derivative: less noise than a central difference.
      const double gx =
          (3.0 * (w.At(x + 1, y - 1) - w.At(x - 1, y - 1)) + 10.0 * (w.At(x + 1, y) - w.At(x - 1, y)) +
           3.0 * (w.At(x + 1, y + 1) - w.At(x - 1, y + 1))) /
          32.0;
      const double gy =
          (3.0 * (w.At(x - 1, y + 1) - w.At(x - 1, y - 1)) + 10.0 * (w.At(x, y + 1) - w.At(x, y - 1)) +
           3.0 * (w.At(x + 1, y + 1) - w.At(x + 1, y - 1))) /
          32.0;
      const Eigen::Vector2d g(gx, gy);
      const Eigen::Matrix2d ggt = w.Weight(x, y) * g * g.transpose();
      a += ggt;
      b += ggt * Eigen::Vector2d(x, y);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(a);
  const double largest = eigen.eigenvalues()[1];
  *isotropy = largest > 0.0 ? eigen.eigenvalues()[0] / largest : 0.0;
  if (!(*isotropy >= options.min_isotropy)) return XJunctionStatus::kNoStructure;
  *next = a.ldlt().solve(b);
  return XJunctionStatus::kRefined;
}

}  // namespace

XJunctionSummary RefineXJunction(const tagdb::GrayImage& image, const XJunctionOptions& options,
                                 Eigen::Vector2d* pixel) {
  XJunctionSummary summary;
  const Eigen::Vector2d start = *pixel;
  Eigen::Vector2d q = start;
  const int reach = static_cast<int>(std::ceil(options.radius_px));
  const double sigma = 0.5 * options.radius_px;  // Gaussian weight: the centre counts most.
  const auto step = options.method == XJunctionMethod::kSaddle ? &SaddleStep : &GradientStep;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    summary.iterations = iteration + 1;
    const int cx = static_cast<int>(std::lround(q.x())), cy = static_cast<int>(std::lround(q.y()));
    if (cx - reach < 1 || cy - reach < 1 || cx + reach >= image.width - 1 || cy + reach >= image.height - 1) {
      summary.status = XJunctionStatus::kOutside;
      return summary;
    }
    Eigen::Vector2d next;
    summary.status = step(Window{image, q, cx, cy, reach, sigma}, options, &next, &summary.isotropy);
    if (summary.status != XJunctionStatus::kRefined) return summary;
    const double moved = (next - q).norm();
    q = next;
    if ((q - start).norm() > options.max_shift_px) {
      summary.status = XJunctionStatus::kMovedTooFar;
      return summary;
    }
    if (moved < options.converged_px) break;
  }
  summary.shift_px = (q - start).norm();
  summary.status = XJunctionStatus::kRefined;
  *pixel = q;
  return summary;
}

}  // namespace twintag::calib
