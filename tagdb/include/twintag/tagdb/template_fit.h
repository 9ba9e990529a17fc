#pragma once
// Sub-pixel corners of a small tag by fitting its whole printed pattern to the
// image: the decoded id gives the bitmap, and a homography, a blur and the
// dark/light levels are solved so that the blurred bitmap matches every pixel
// of the tag. A tag 10-30 px across has too few pixels per border edge for
// edge fitting (corner_refinement.h), but its interior bit edges carry as much
// information again; on rendered JPEG tags of 10-32 px the corner error is a
// quarter of the library's and of our edge refinement's (TemplateFit.*,
// docs/survey.md).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ceres {
class CostFunction;
}

namespace twintag::tagdb {

struct TemplateFitOptions {
  // For the detector: tags whose shortest edge is below this are fitted (and
  // go to the edge refinement if the fit fails); larger ones go to the edge
  // refinement only, as precise there and cheaper.
  double preferred_below_px = 32.0;
  double min_edge_px = 6.0;  // Below this the library's corners stay.
  int max_iterations = 30;
  double max_shift_px = 2.0;      // A fitted corner further away is rejected.
  double min_contrast_dn = 20.0;  // Light minus dark of the fit.
  double max_blur_px = 3.0;       // A fitted blur above this is rejected.
  double max_rms_share = 0.25;    // Fit RMS over the image's contrast above this is rejected.
  double clip_dn = 255.0;         // Sensor clip: the model is clipped there too.
  int max_pixels = 3000;          // A larger tag is fitted on every n-th pixel.
  bool fit_gamma = true;          // Solve the tone curve's exponent too.

  std::string Check() const;  // Empty if valid, else the reason.
};

enum class TemplateFitStatus { kFitted, kOutOfRange, kTooFewPixels, kNoConvergence, kRejected };

struct TemplateFitSummary {
  TemplateFitStatus status = TemplateFitStatus::kOutOfRange;
  int pixels = 0;  // Residuals used.
  int iterations = 0;
  double rms_dn = 0.0;  // Of the pixels about the fitted pattern.
  double dark_dn = 0.0, light_dn = 0.0;
  double blur_px = 0.0;       // Gaussian sigma, pixel integration included.
  double gamma = 1.0;         // Image value ~ light^gamma between the levels.
  double max_shift_px = 0.0;  // Largest corner move from the start.
};

// `bitmap` is the family's total_width x total_width bitmap of the decoded id
// (TagFamily::Bitmap: row 0 at the top, 0 black, 255 white) and
// `border_width` the cells across the black border square. `corners_px` in
// the detector's order (left-bottom, right-bottom, right-top, left-top of the
// printed tag), OpenCV pixel convention; replaced only when kFitted. The fit
// is in image pixels: distortion is negligible across a tag this small.
TemplateFitSummary FitTagTemplate(const uint8_t* gray, int width, int height, int stride,
                                  const std::vector<uint8_t>& bitmap, int total_width, int border_width,
                                  const TemplateFitOptions& options,
                                  std::array<Eigen::Vector2d, 4>* corners_px);

// For the gradient check in the tests: the fit's cost (the caller owns it) over `samples` (normalised pixel
// x, y and gray value), with parameter blocks tag_from_pixel (8), levels (dark, light, ramp u, ramp v), blur
// (1) and gamma (1).
ceres::CostFunction* CreatePatternCostForTest(const std::vector<uint8_t>& bitmap, int total_width,
                                              const std::vector<Eigen::Vector3d>& samples, double scale,
                                              double clip_dn, double huber_dn);

}  // namespace twintag::tagdb
