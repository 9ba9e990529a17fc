#pragma once
// AprilTag detection over the AprilTag library (Debian's 3.3), returning ids,
// decision margins and corners in pixels. Corners follow the library order
// (left-bottom, right-bottom, right-top, left-top of the printed tag) and the
// pixel-centre convention of OpenCV (integer = centre of a pixel).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/enum_names.h"
#include "twintag/tagdb/corner_refinement.h"
#include "twintag/tagdb/template_fit.h"

namespace twintag::tagdb {

struct DetectorOptions {
  std::string family = "tag36h11";
  double decimate = 1.0;    // quad_decimate: >1 is faster, less precise.
  double blur_sigma = 0.0;  // quad_sigma: Gaussian blur before quads.
  bool refine_edges = true;
  int threads = 1;
  int max_hamming = 0;  // Bits corrected; 0 keeps false positives rare.
  double min_decision_margin = 20.0;
  // Quads whose black/white contrast is below this (gray levels) are dropped
  // before decoding. The library's 5 lets texture and noise through as
  // thousands of candidates; printed tags have contrast far above 20.
  int min_white_black_diff = 20;
  // Our own sub-pixel corners on top of the library's: tags whose shortest
  // edge is below template_fit.max_edge_px by fitting the whole pattern
  // (template_fit.h), larger ones (or a failed fit) by their border edges
  // (corner_refinement.h).
  bool refine_corners = true;
  CornerRefinementOptions corner_refinement;
  TemplateFitOptions template_fit;
  // 2: search a 2x (bicubic) enlarged image as well, which finds tags down to
  // about 10 px across that the library misses at full size; four times the
  // pixels to search. Corners are refined in the original image.
  int upsample = 1;

  std::string Check() const;  // Empty if valid, else the reason.
};

enum class CornerMethod { kLibrary, kEdges, kTemplate };
inline constexpr EnumName<CornerMethod> kCornerMethodNames[] = {
    {CornerMethod::kLibrary, "library"},
    {CornerMethod::kEdges, "edges"},
    {CornerMethod::kTemplate, "template"},
};
inline const char* CornerMethodName(CornerMethod method) { return NameOf(kCornerMethodNames, method); }

struct TagDetection {
  int id = 0;
  int hamming = 0;
  double decision_margin = 0.0;
  std::array<Eigen::Vector2d, 4> corners_px;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();
  CornerMethod corner_method = CornerMethod::kLibrary;  // kLibrary: as detected.
  bool corners_refined() const { return corner_method != CornerMethod::kLibrary; }
};

class TagDetector {
 public:
  // `camera` lets the corner refinement fit straight edges in undistorted
  // pixels; without it edges are fitted in the image. Throws
  // std::invalid_argument for bad options.
  explicit TagDetector(const DetectorOptions& options, const CameraModel& camera = CameraModel());
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // `gray` is row-major 8-bit, `stride` bytes per row.
  std::vector<TagDetection> Detect(const uint8_t* gray, int width, int height, int stride) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twintag::tagdb
