#include "twintag/localization/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace twintag::localization {
namespace {

// 1D squared distance transform (lower envelope of parabolas) of f into d;
// f is +inf where there is nothing. v and z are scratch of size n and n + 1.
void Transform1D(const double* f, int n, double* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] is -inf, so k stays >= 0.
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

DistanceField DistanceField::Build(const mapping::OccupancyGrid& grid, double max_distance_m) {
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    throw std::invalid_argument("laser_likelihood_max_dist must be > 0");
  }
  if (grid.width() <= 0 || grid.height() <= 0) throw std::invalid_argument("the map is empty");
  DistanceField field;
  field.width_ = grid.width();
  field.height_ = grid.height();
  field.resolution_m_ = grid.resolution();
  field.inv_resolution_ = 1.0 / grid.resolution();
  field.max_distance_m_ = max_distance_m;
  field.metres_per_code_ = max_distance_m / kMaxCode;
  field.grid_from_map_ = grid.origin().inverse();
  const int w = field.width_;
  const int h = field.height_;
  // Beyond the clamp nothing matters, so distances saturate at cap cells; the
  // column pass is a two-sweep integer distance, cache-friendly row by row.
  const int cap = static_cast<int>(std::ceil(max_distance_m / grid.resolution())) + 1;
  std::vector<uint16_t> vertical(static_cast<size_t>(w) * h);
  const std::vector<int8_t>& cells = grid.cells();
  for (int c = 0; c < w; ++c) vertical[c] = cells[c] > 50 ? 0 : cap;
  for (int r = 1; r < h; ++r) {
    const size_t row = static_cast<size_t>(r) * w;
    for (int c = 0; c < w; ++c) {
      vertical[row + c] =
          cells[row + c] > 50 ? 0 : static_cast<uint16_t>(std::min<int>(cap, vertical[row - w + c] + 1));
    }
  }
  for (int r = h - 2; r >= 0; --r) {
    const size_t row = static_cast<size_t>(r) * w;
    for (int c = 0; c < w; ++c) {
      vertical[row + c] =
          std::min<uint16_t>(vertical[row + c], static_cast<uint16_t>(vertical[row + w + c] + 1));
    }
  }
  field.codes_.assign(static_cast<size_t>(w) * h, kMaxCode);
  std::vector<double> f(w), d(w), z(w + 1);
  std::vector<int> v(w);
  const double inf = std::numeric_limits<double>::infinity();
  const double code_per_cell = grid.resolution() / field.metres_per_code_;
  for (int r = 0; r < h; ++r) {
    const size_t row = static_cast<size_t>(r) * w;
    for (int c = 0; c < w; ++c) {
      const int g = vertical[row + c];
      f[c] = g >= cap ? inf : static_cast<double>(g) * g;
    }
    Transform1D(f.data(), w, d.data(), v.data(), z.data());
    for (int c = 0; c < w; ++c) {
      const double code = std::sqrt(d[c]) * code_per_cell;
      field.codes_[row + c] = code >= kMaxCode ? kMaxCode : static_cast<uint16_t>(std::lround(code));
    }
  }
  return field;
}

double DistanceField::DistanceAt(const Eigen::Vector2d& point_in_map) const {
  const Eigen::Vector2d p = grid_from_map_ * point_in_map;
  return CodeToMetres(CodeAtGridPoint(p.x(), p.y()));
}

}  // namespace twintag::localization
