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
// The saddle point of a quadratic surface fitted (Gaussian-weighted) to the
// intensities around the junction; the fit itself smooths the noise.
XJunctionSummary RefineSaddle(const tagdb::GrayImage& image, const XJunctionOptions& options,
                              Eigen::Vector2d* pixel) {
  XJunctionSummary summary;
  const Eigen::Vector2d start = *pixel;
  Eigen::Vector2d q = start;
  const int reach = static_cast<int>(std::ceil(options.radius_px));
  const double sigma = 0.5 * options.radius_px;
  const uint8_t* data = image.data();
  const int w = image.width;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    summary.iterations = iteration + 1;
    const int cx = static_cast<int>(std::lround(q.x())), cy = static_cast<int>(std::lround(q.y()));
    if (cx - reach < 1 || cy - reach < 1 || cx + reach >= image.width - 1 || cy + reach >= image.height - 1) {
      summary.status = XJunctionStatus::kOutside;
      return summary;
    }
    Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (int y = cy - reach; y <= cy + reach; ++y) {
      for (int x = cx - reach; x <= cx + reach; ++x) {
        const double dx = x - q.x(), dy = y - q.y();
        const double weight = std::exp(-(dx * dx + dy * dy) / (2.0 * sigma * sigma));
        Eigen::Matrix<double, 6, 1> row;
        row << dx * dx, dx * dy, dy * dy, dx, dy, 1.0;
        ata += weight * row * row.transpose();
        atb += weight * row * static_cast<double>(data[y * w + x]);
      }
    }
    const Eigen::Matrix<double, 6, 1> c = ata.ldlt().solve(atb);
    Eigen::Matrix2d h;
    h << 2.0 * c[0], c[1], c[1], 2.0 * c[2];
    if (!(h.determinant() < 0.0)) {
      summary.status = XJunctionStatus::kNoStructure;
      return summary;
    }
    const Eigen::Vector2d step = -h.inverse() * Eigen::Vector2d(c[3], c[4]);
    q += step;
    if ((q - start).norm() > options.max_shift_px) {
      summary.status = XJunctionStatus::kMovedTooFar;
      return summary;
    }
    if (step.norm() < options.converged_px) break;
  }
  summary.shift_px = (q - start).norm();
  summary.status = XJunctionStatus::kRefined;
  *pixel = q;
  return summary;
}
}  // namespace

XJunctionSummary RefineXJunction(const tagdb::GrayImage& image, const XJunctionOptions& options,
                                 Eigen::Vector2d* pixel) {
  if (options.method == XJunctionMethod::kSaddle) return RefineSaddle(image, options, pixel);
  XJunctionSummary summary;
  const Eigen::Vector2d start = *pixel;
  Eigen::Vector2d q = start;
  const int reach = static_cast<int>(std::ceil(options.radius_px));
  const double sigma = 0.5 * options.radius_px;  // Gaussian weight: the centre counts most.
  const uint8_t* data = image.data();
  const int w = image.width;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    summary.iterations = iteration + 1;
    const int cx = static_cast<int>(std::lround(q.x())), cy = static_cast<int>(std::lround(q.y()));
    if (cx - reach < 1 || cy - reach < 1 || cx + reach >= image.width - 1 || cy + reach >= image.height - 1) {
      summary.status = XJunctionStatus::kOutside;
      return summary;
    }
    Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int y = cy - reach; y <= cy + reach; ++y) {
      for (int x = cx - reach; x <= cx + reach; ++x) {
        const double dx = x - q.x(), dy = y - q.y();
        const double weight = std::exp(-(dx * dx + dy * dy) / (2.0 * sigma * sigma));
        // Scharr's 3x3 derivative: less noise than a central difference.
        const uint8_t* r0 = data + (y - 1) * w + x;
        const uint8_t* r1 = data + y * w + x;
        const uint8_t* r2 = data + (y + 1) * w + x;
        const double gx = (3.0 * (r0[1] - r0[-1]) + 10.0 * (r1[1] - r1[-1]) + 3.0 * (r2[1] - r2[-1])) / 32.0;
        const double gy = (3.0 * (r2[-1] - r0[-1]) + 10.0 * (r2[0] - r0[0]) + 3.0 * (r2[1] - r0[1])) / 32.0;
        const Eigen::Vector2d g(gx, gy);
        const Eigen::Matrix2d ggt = weight * g * g.transpose();
        a += ggt;
        b += ggt * Eigen::Vector2d(x, y);
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(a);
    const double largest = eigen.eigenvalues()[1];
    summary.isotropy = largest > 0.0 ? eigen.eigenvalues()[0] / largest : 0.0;
    if (!(summary.isotropy >= options.min_isotropy)) {
      summary.status = XJunctionStatus::kNoStructure;
      return summary;
    }
    const Eigen::Vector2d next = a.ldlt().solve(b);
    const double step = (next - q).norm();
    q = next;
    if ((q - start).norm() > options.max_shift_px) {
      summary.status = XJunctionStatus::kMovedTooFar;
      return summary;
    }
    if (step < options.converged_px) break;
  }
  summary.shift_px = (q - start).norm();
  summary.status = XJunctionStatus::kRefined;
  *pixel = q;
  return summary;
}

}  // namespace twintag::calib
