#pragma once
// Sub-pixel position of an X-junction (where two dark and two light
// quadrants meet, as at every tag corner of a Kalibr grid, whose corner
// squares touch the tags diagonally). Two estimators: the saddle point of a
// quadratic surface fitted to the intensities (default; 0.189 px
// calibration RMS on the real D435i frames against 0.214), or the point to
// which every gradient in the window is perpendicular (Foerstner; better on
// sharp renderings). Blur, a clipped white and a tilted view leave both
// symmetric, unlike an edge fit.

#include <Eigen/Core>
#include <optional>

#include "twintag/tagdb/gray_image.h"

namespace twintag::calib {

enum class XJunctionMethod { kSaddle, kGradient };

struct XJunctionOptions {
  double radius_px = 3.0;  // Window half-size; keep it under the junction's nearest other edge.
  int max_iterations = 10;
  double converged_px = 0.005;
  double max_shift_px = 1.0;  // From the start; further means another feature.
  double min_isotropy = 0.1;  // kGradient: smaller/larger eigenvalue of the gradient matrix.
  XJunctionMethod method = XJunctionMethod::kSaddle;
  std::string Check() const;
};

enum class XJunctionStatus { kRefined, kNoStructure, kMovedTooFar, kOutside };

struct XJunctionSummary {
  XJunctionStatus status = XJunctionStatus::kOutside;
  int iterations = 0;
  double shift_px = 0.0;
  double isotropy = 0.0;
};

// `pixel` (OpenCV convention) is replaced only when the status is kRefined.
XJunctionSummary RefineXJunction(const tagdb::GrayImage& image, const XJunctionOptions& options,
                                 Eigen::Vector2d* pixel);

}  // namespace twintag::calib
