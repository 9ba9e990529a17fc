#pragma once
// The scan refinement's cost surface over a distance field: 1 - closeness of
// a point to the nearest wall, closeness = peak * exp(-d^2 / (2 sigma^2)),
// sampled at the cell centres and interpolated by bicubic Catmull-Rom
// splines (the interpolant of ceres::BiCubicInterpolator), with its exact
// first and second derivatives, so that a Newton step needs one pass over
// the points and no automatic differentiation. Outside the map the cost is 1.

#include <Eigen/Core>
#include <vector>

#include "twintag/localization/likelihood_field.h"

namespace twintag::localization {

// The surface at one point, in grid metres (x along columns, y along rows).
struct SurfaceSample {
  double value = 1.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
};

class ClosenessSurface {
 public:
  // The field must outlive the surface.
  ClosenessSurface(const DistanceField* field, double sigma_m, double peak);

  // At grid-metre coordinates (a map point through field->grid_from_map()).
  double Value(double x_grid_m, double y_grid_m) const;
  SurfaceSample Sample(double x_grid_m, double y_grid_m) const;
  // The sampled value of a cell (1 outside the map).
  double CellValue(int col, int row) const;
  // The closeness of the cell holding a grid-metre point (0 outside).
  double CellCloseness(double x_grid_m, double y_grid_m) const;

  const DistanceField& field() const { return *field_; }

 private:
  // The 4 x 4 cell values around a point, rows first, and where in its cell
  // (between the second and third samples) the point lies.
  struct Patch {
    double p[4][4];
    double t_col = 0.0, t_row = 0.0;
  };
  Patch PatchAt(double x_grid_m, double y_grid_m) const;
  // The 4 x 4 cell values around (col0, row0), rows first.
  void Neighbourhood(int col0, int row0, double p[4][4]) const;

  const DistanceField* field_;
  double inv_resolution_;
  std::vector<float> closeness_by_code_;  // By code >> kShift.
  static constexpr int kShift = 4;
};

}  // namespace twintag::localization
