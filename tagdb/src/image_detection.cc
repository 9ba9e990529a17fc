#include "twintag/tagdb/image_detection.h"

#include <algorithm>
#include <atomic>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "twintag/common/progress.h"

namespace twintag::tagdb {

std::vector<ImageDetections> DetectInImages(const Dataset& dataset, const DetectorOptions& options,
                                            int threads, bool progress) {
  std::vector<ImageDetections> out(dataset.images.size());
  if (dataset.images.empty()) return out;
  const TagDetector check(options);  // Throws on bad options before any thread starts.
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers =
      std::clamp(threads > 0 ? threads : hardware, 1, static_cast<int>(dataset.images.size()));
  std::atomic<size_t> next{0};
  std::atomic<long> done{0};
  Progress bar("detecting tags", static_cast<long>(dataset.images.size()), progress);
  auto work = [&]() {
    const TagDetector detector(options, dataset.camera.value_or(CameraModel()));
    for (size_t i = next++; i < dataset.images.size(); i = next++) {
      const cv::Mat gray = cv::imread(dataset.PathOf(dataset.images[i].file), cv::IMREAD_GRAYSCALE);
      if (gray.empty()) {
        out[i].readable = false;
      } else {
        out[i].detections = detector.Detect(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step));
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  bar.Update(done);
  bar.Finish();
  return out;
}

}  // namespace twintag::tagdb
