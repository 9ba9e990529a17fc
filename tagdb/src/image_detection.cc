#include "twintag/tagdb/image_detection.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "twintag/common/parallel.h"
#include "twintag/common/progress.h"

namespace twintag::tagdb {

std::vector<ImageDetections> DetectInImages(const Dataset& dataset, const DetectorOptions& options,
                                            int threads, bool progress) {
  std::vector<ImageDetections> out(dataset.images.size());
  if (dataset.images.empty()) return out;
  const TagDetector check(options);  // Throws on bad options before any thread starts.
  std::atomic<long> done{0};
  Progress bar("detecting tags", static_cast<long>(dataset.images.size()), progress);
  ParallelFor(dataset.images.size(), threads, [&]() -> std::function<void(size_t)> {
    auto detector = std::make_shared<const TagDetector>(options, dataset.camera.value_or(CameraModel()));
    return [&, detector](size_t i) {
      const cv::Mat gray = cv::imread(dataset.PathOf(dataset.images[i].file), cv::IMREAD_GRAYSCALE);
      if (gray.empty()) {
        out[i].readable = false;
      } else {
        out[i].width = gray.cols;
        out[i].height = gray.rows;
        out[i].detections = detector->Detect(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step));
      }
      ++done;
    };
  });
  bar.Update(done);
  bar.Finish();
  return out;
}

}  // namespace twintag::tagdb
