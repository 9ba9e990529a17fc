#include "twintag/tagdb/detector.h"

#include <apriltag/apriltag.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {

std::string DetectorOptions::Check() const {
  if (!(decimate >= 1.0)) return "decimate must be >= 1";
  if (!(blur_sigma >= 0.0)) return "blur_sigma must be >= 0";
  if (threads < 1) return "threads must be >= 1";
  if (max_hamming < 0 || max_hamming > 2) return "max_hamming must be 0, 1 or 2";
  if (!std::isfinite(min_decision_margin)) return "min_decision_margin must be finite";
  if (min_white_black_diff < 0 || min_white_black_diff > 255)
    return "min_white_black_diff must be in [0, 255]";
  if (upsample != 1 && upsample != 2) return "upsample must be 1 or 2";
  if (refine_corners) {
    if (const std::string why = corner_refinement.Check(); !why.empty()) return "corner_refinement: " + why;
    if (const std::string why = template_fit.Check(); !why.empty()) return "template_fit: " + why;
  }
  return "";
}

namespace {

constexpr double kLibraryPixelOffset = 0.5;
constexpr int kUpsampleFactor = 2;

double ShortestEdge(const std::array<Eigen::Vector2d, 4>& corners) {
  double shortest = 1e300;
  for (int k = 0; k < 4; ++k) shortest = std::min(shortest, (corners[(k + 1) % 4] - corners[k]).norm());
  return shortest;
}

// The same tag found in both passes: same id, centres closer than a third of
// its shortest edge.
bool SameTag(const TagDetection& a, const TagDetection& b) {
  return a.id == b.id && (a.center_px - b.center_px).norm() < ShortestEdge(a.corners_px) / 3.0;
}

}  // namespace

struct TagDetector::Impl {
  DetectorOptions options;
  std::unique_ptr<TagFamily> family;
  apriltag_detector_t* detector = nullptr;
  CameraModel camera;
  CornerRefinementOptions refinement;
};

TagDetector::TagDetector(const DetectorOptions& options, const CameraModel& camera)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  impl_->options = options;
  impl_->family = TagFamily::Create(options.family);
  impl_->camera = camera;
  impl_->refinement = options.corner_refinement;
  impl_->refinement.bits_across = impl_->family->width_at_border();
  impl_->refinement.border_cells = impl_->family->border_cells();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family->native(), options.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(options.decimate);
  impl_->detector->quad_sigma = static_cast<float>(options.blur_sigma);
  impl_->detector->refine_edges = options.refine_edges;
  impl_->detector->nthreads = options.threads;
  impl_->detector->qtp.min_white_black_diff = options.min_white_black_diff;
}

TagDetector::~TagDetector() {
  if (impl_ && impl_->detector) apriltag_detector_destroy(impl_->detector);
}

namespace {

// The library's detections, converted to our pixel convention and, for an
// enlarged image, to the original image's pixels.
std::vector<TagDetection> RunLibrary(apriltag_detector_t* detector, const DetectorOptions& options,
                                     const uint8_t* gray, int width, int height, int stride, int factor) {
  image_u8_t image{width, height, stride, const_cast<uint8_t*>(gray)};
  zarray_t* found = apriltag_detector_detect(detector, &image);
  std::vector<TagDetection> out;
  // In OpenCV's convention pixel x of an image enlarged n times by
  // cv::resize sits at (x + 0.5) / n - 0.5 of the original.
  const double half = 0.5 * (1.0 / factor - 1.0);
  auto convert = [&](const double* p) {
    // The 3.3 library puts pixel centres at +0.5 (its corner origin is the
    // image's top-left edge); we use OpenCV's convention, centres at integers.
    return Eigen::Vector2d((p[0] - kLibraryPixelOffset) / factor + half,
                           (p[1] - kLibraryPixelOffset) / factor + half);
  };
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->hamming > options.max_hamming || d->decision_margin < options.min_decision_margin) continue;
    TagDetection detection;
    detection.id = d->id;
    detection.hamming = d->hamming;
    detection.decision_margin = d->decision_margin;
    for (int k = 0; k < 4; ++k) detection.corners_px[k] = convert(d->p[k]);
    detection.center_px = convert(d->c);
    out.push_back(detection);
  }
  apriltag_detections_destroy(found);
  return out;
}

}  // namespace

std::vector<TagDetection> TagDetector::Detect(const uint8_t* gray, int width, int height, int stride) const {
  const DetectorOptions& options = impl_->options;
  std::vector<TagDetection> out = RunLibrary(impl_->detector, options, gray, width, height, stride, 1);
  if (options.upsample == kUpsampleFactor) {
    const cv::Mat original(height, width, CV_8UC1, const_cast<uint8_t*>(gray), static_cast<size_t>(stride));
    cv::Mat enlarged;
    cv::resize(original, enlarged, cv::Size(), kUpsampleFactor, kUpsampleFactor, cv::INTER_CUBIC);
    for (const TagDetection& extra :
         RunLibrary(impl_->detector, options, enlarged.data, enlarged.cols, enlarged.rows,
                    static_cast<int>(enlarged.step), kUpsampleFactor)) {
      const bool known =
          std::any_of(out.begin(), out.end(), [&](const TagDetection& d) { return SameTag(d, extra); });
      if (!known) out.push_back(extra);
    }
  }
  if (!options.refine_corners) return out;
  const int total_width = impl_->family->total_width(), border_width = impl_->family->width_at_border();
  const TemplateFitOptions& fit_options = options.template_fit;
  for (TagDetection& detection : out) {
    // Small tags: the whole-pattern fit, else the edges. Large ones: the edges
    // only (a fit of a tag whose white ring is clipped is not trustworthy).
    if (ShortestEdge(detection.corners_px) < fit_options.preferred_below_px) {
      const TemplateFitSummary fit =
          FitTagTemplate(gray, width, height, stride, impl_->family->Bitmap(detection.id), total_width,
                         border_width, fit_options, &detection.corners_px);
      if (fit.status == TemplateFitStatus::kFitted) {
        detection.corner_method = CornerMethod::kTemplate;
        continue;
      }
    }
    const CornerRefinementSummary refined = RefineTagCorners(gray, width, height, stride, impl_->camera,
                                                             impl_->refinement, &detection.corners_px);
    if (refined.status == CornerRefinementStatus::kRefined) {
      detection.corner_method = CornerMethod::kEdges;
    }
  }
  return out;
}

}  // namespace twintag::tagdb
