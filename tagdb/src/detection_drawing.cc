#include "twintag/tagdb/detection_drawing.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::tagdb {

namespace {
// Fixed-point drawing keeps sub-pixel corners where they are.
constexpr int kShiftBits = 4;
cv::Point Fixed(const Eigen::Vector2d& p) {
  return cv::Point(cvRound(p.x() * (1 << kShiftBits)), cvRound(p.y() * (1 << kShiftBits)));
}
}  // namespace

void WriteDetectionDrawing(const GrayImage& image, const std::vector<TagDetection>& detections,
                           const std::string& png_path) {
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data()));
  cv::Mat canvas;
  cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  const cv::Scalar outline(0, 200, 0), first(0, 0, 255), label(255, 80, 0);
  for (const TagDetection& d : detections) {
    for (int k = 0; k < 4; ++k) {
      cv::line(canvas, Fixed(d.corners_px[k]), Fixed(d.corners_px[(k + 1) % 4]), outline, 1, cv::LINE_AA,
               kShiftBits);
    }
    cv::circle(canvas, Fixed(d.corners_px[0]), 3 << kShiftBits, first, 1, cv::LINE_AA, kShiftBits);
    cv::putText(canvas, std::to_string(d.id),
                cv::Point(cvRound(d.center_px.x()) - 6, cvRound(d.center_px.y()) + 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, label, 1, cv::LINE_AA);
  }
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", canvas, png)) throw JobError("could not encode " + png_path);
  WriteStringAtomically(png_path, std::string(png.begin(), png.end()));
}

}  // namespace twintag::tagdb
