#include "twintag/localization/closeness_surface.h"

#include <algorithm>
#include <cmath>

namespace twintag::localization {
namespace {

// Catmull-Rom weights of the four samples around t in [0, 1) and their
// first and second derivatives in t.
struct SplineWeights {
  double w[4], dw[4], ddw[4];
  explicit SplineWeights(double t) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
    w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
    w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
    dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
    dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
    dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
    ddw[0] = -3.0 * t + 2.0;
    ddw[1] = 9.0 * t - 5.0;
    ddw[2] = -9.0 * t + 4.0;
    ddw[3] = 3.0 * t - 1.0;
  }
};

}  // namespace

ClosenessSurface::ClosenessSurface(const DistanceField* field, double sigma_m, double peak)
    : field_(field), inv_resolution_(1.0 / field->resolution()) {
  const int entries = (DistanceField::kMaxCode >> kShift) + 1;
  closeness_by_code_.resize(entries);
  for (int i = 0; i < entries; ++i) {
    const double d =
        field->CodeToMetres(static_cast<uint16_t>(std::min<int>(DistanceField::kMaxCode, i << kShift)));
    closeness_by_code_[i] = static_cast<float>(peak * std::exp(-d * d / (2.0 * sigma_m * sigma_m)));
  }
}

double ClosenessSurface::CellValue(int col, int row) const {
  const DistanceField& f = *field_;
  if (row < 0 || col < 0 || row >= f.height() || col >= f.width()) return 1.0;
  return 1.0 - closeness_by_code_[f.code(col, row) >> kShift];
}

double ClosenessSurface::CellCloseness(double x_grid_m, double y_grid_m) const {
  const uint16_t code = field_->CodeAtGridPoint(x_grid_m, y_grid_m);
  return code == DistanceField::kMaxCode ? 0.0 : closeness_by_code_[code >> kShift];
}

void ClosenessSurface::Neighbourhood(int col0, int row0, double p[4][4]) const {
  const DistanceField& f = *field_;
  if (col0 >= 1 && row0 >= 1 && col0 + 2 < f.width() && row0 + 2 < f.height()) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j)
        p[i][j] = 1.0 - closeness_by_code_[f.code(col0 - 1 + j, row0 - 1 + i) >> kShift];
    }
    return;
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) p[i][j] = CellValue(col0 - 1 + j, row0 - 1 + i);
  }
}

ClosenessSurface::Patch ClosenessSurface::PatchAt(double x_grid_m, double y_grid_m) const {
  // Samples sit at cell centres: cell (col, row) is at ((col + 0.5) r, (row + 0.5) r).
  const double c = x_grid_m * inv_resolution_ - 0.5, r = y_grid_m * inv_resolution_ - 0.5;
  const double col_floor = std::floor(c), row_floor = std::floor(r);
  Patch patch;
  Neighbourhood(static_cast<int>(col_floor), static_cast<int>(row_floor), patch.p);
  patch.t_col = c - col_floor;
  patch.t_row = r - row_floor;
  return patch;
}

double ClosenessSurface::Value(double x_grid_m, double y_grid_m) const {
  const Patch patch = PatchAt(x_grid_m, y_grid_m);
  const SplineWeights wc(patch.t_col), wr(patch.t_row);
  double value = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto& row = patch.p[i];
    value += wr.w[i] * (wc.w[0] * row[0] + wc.w[1] * row[1] + wc.w[2] * row[2] + wc.w[3] * row[3]);
  }
  return value;
}

SurfaceSample ClosenessSurface::Sample(double x_grid_m, double y_grid_m) const {
  const Patch patch = PatchAt(x_grid_m, y_grid_m);
  const auto& p = patch.p;
  const SplineWeights wc(patch.t_col), wr(patch.t_row);
  double f = 0.0, f_c = 0.0, f_r = 0.0, f_cc = 0.0, f_rr = 0.0, f_rc = 0.0;
  for (int i = 0; i < 4; ++i) {
    double row = 0.0, row_c = 0.0, row_cc = 0.0;
    for (int j = 0; j < 4; ++j) {
      row += wc.w[j] * p[i][j];
      row_c += wc.dw[j] * p[i][j];
      row_cc += wc.ddw[j] * p[i][j];
    }
    f += wr.w[i] * row;
    f_r += wr.dw[i] * row;
    f_rr += wr.ddw[i] * row;
    f_c += wr.w[i] * row_c;
    f_rc += wr.dw[i] * row_c;
    f_cc += wr.w[i] * row_cc;
  }
  const double k = inv_resolution_, k2 = k * k;
  SurfaceSample s;
  s.value = f;
  s.gradient = Eigen::Vector2d(f_c * k, f_r * k);
  s.hessian << f_cc * k2, f_rc * k2, f_rc * k2, f_rr * k2;
  return s;
}

}  // namespace twintag::localization
