#include "twintag/tagdb/detector.h"

#include <apriltag/apriltag.h>

#include <cmath>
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
  if (refine_corners) {
    if (const std::string why = corner_refinement.Check(); !why.empty()) return "corner_refinement: " + why;
  }
  return "";
}

namespace {
constexpr double kLibraryPixelOffset = 0.5;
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
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, static_cast<apriltag_family_t*>(impl_->family->native()),
                                    options.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(options.decimate);
  impl_->detector->quad_sigma = static_cast<float>(options.blur_sigma);
  impl_->detector->refine_edges = options.refine_edges;
  impl_->detector->nthreads = options.threads;
  impl_->detector->qtp.min_white_black_diff = options.min_white_black_diff;
}

TagDetector::~TagDetector() {
  if (impl_ && impl_->detector) apriltag_detector_destroy(impl_->detector);
}

std::vector<TagDetection> TagDetector::Detect(const uint8_t* gray, int width, int height, int stride) const {
  image_u8_t image{width, height, stride, const_cast<uint8_t*>(gray)};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &image);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    if (d->hamming > impl_->options.max_hamming || d->decision_margin < impl_->options.min_decision_margin) {
      continue;
    }
    TagDetection detection;
    detection.id = d->id;
    detection.hamming = d->hamming;
    detection.decision_margin = d->decision_margin;
    // The 3.3 library puts pixel centres at +0.5 (its corner origin is the
    // image's top-left edge); we use OpenCV's convention, centres at integers.
    for (int k = 0; k < 4; ++k) {
      detection.corners_px[k] =
          Eigen::Vector2d(d->p[k][0] - kLibraryPixelOffset, d->p[k][1] - kLibraryPixelOffset);
    }
    detection.center_px = Eigen::Vector2d(d->c[0] - kLibraryPixelOffset, d->c[1] - kLibraryPixelOffset);
    if (impl_->options.refine_corners) {
      const CornerRefinementSummary refined =
          RefineTagCorners(gray, width, height, stride, impl_->camera, impl_->refinement, &detection.corners_px);
      detection.corners_refined = refined.status == CornerRefinementStatus::kRefined;
    }
    out.push_back(detection);
  }
  apriltag_detections_destroy(found);
  return out;
}

}  // namespace twintag::tagdb
