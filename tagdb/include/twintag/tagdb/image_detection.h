#pragma once
// AprilTag detection over every image of a dataset, in parallel; the result
// is per image, so it does not depend on the thread count.

#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/tagdb/detector.h"

namespace twintag::tagdb {

struct ImageDetections {
  bool readable = true;       // False: the file did not decode (named by the caller).
  int width = 0, height = 0;  // Of the image, when it decoded.
  std::vector<TagDetection> detections;
};

// threads 0 = all cores. Throws std::invalid_argument for bad options.
std::vector<ImageDetections> DetectInImages(const Dataset& dataset, const DetectorOptions& options,
                                            int threads, bool progress);

}  // namespace twintag::tagdb
