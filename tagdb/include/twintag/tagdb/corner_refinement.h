#pragma once
// Sub-pixel refinement of a tag's four outer corners from the image: each
// border edge is located to a fraction of a pixel at many points along it (the
// crossing of the dark/light mid level on a profile across the edge), the
// points are undistorted through the camera model, a line is fitted to each
// edge and adjacent lines are intersected. Debian's AprilTag 3.3 corners are
// 0.16-0.23 px RMS off on rendered tags; see docs/survey.md for what this
// reaches.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "twintag/common/camera_model.h"

namespace twintag::tagdb {

struct CornerRefinementOptions {
  int iterations = 2;             // Refit with the refined corners as the start.
  double min_edge_px = 12.0;      // Shorter edges are left as detected.
  double corner_margin = 0.12;    // Share of the edge skipped at each end.
  double sample_step_px = 1.0;    // Along the edge.
  double min_contrast_dn = 12.0;  // Dark/light difference for a usable profile.
  double max_shift_px = 1.5;      // A refined corner further away is rejected.
  int bits_across = 8;            // Cells across the black border square (tag36h11: 8).
  // Black border width in cells (Kalibr grids: 2): profiles across an edge
  // reach this far inside, so a start further off still finds the edge.
  int border_cells = 1;

  std::string Check() const;  // Empty if valid, else the reason.
};

enum class CornerRefinementStatus { kRefined, kTooSmall, kTooFewEdgePoints, kRejected };

struct CornerRefinementSummary {
  CornerRefinementStatus status = CornerRefinementStatus::kTooSmall;
  int edge_points = 0;        // Used, over the four edges.
  double max_shift_px = 0.0;  // Largest corner move from the start.
  double line_rms_px = 0.0;   // Edge points about their fitted lines.
};

// `corners_px` in the detector's order, OpenCV pixel convention; replaced by
// the refined corners only when the status is kRefined. `camera` with zero
// distortion (or a default-constructed one with fx = 0) fits in pixels.
CornerRefinementSummary RefineTagCorners(const uint8_t* gray, int width, int height, int stride,
                                         const CameraModel& camera, const CornerRefinementOptions& options,
                                         std::array<Eigen::Vector2d, 4>* corners_px);

}  // namespace twintag::tagdb
