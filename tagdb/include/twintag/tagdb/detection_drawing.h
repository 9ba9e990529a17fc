#pragma once
// A picture of what the detector found, for users to check their tags: the
// image in gray, each tag's outline, its corner 0 marked and its id.

#include <string>
#include <vector>

#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/gray_image.h"

namespace twintag::tagdb {

// Writes a PNG atomically; throws JobError if it cannot be written.
void WriteDetectionDrawing(const GrayImage& image, const std::vector<TagDetection>& detections,
                           const std::string& png_path);

}  // namespace twintag::tagdb
