#pragma once
// Any image a user points the detector at (8- or 16-bit, gray or colour,
// PNG, JPEG, ...) as the 8-bit gray image the detector reads.

#include <cstdint>
#include <string>
#include <vector>

namespace twintag::tagdb {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // Row-major, stride = width.
  int source_bits = 8;          // 8 or 16: the file's depth.
  int source_channels = 1;      // 1, 3 or 4.
  const uint8_t* data() const { return pixels.data(); }
};

// Colour is converted to gray by luminance. 16-bit images are scaled by
// their own largest value (a 12-bit sensor in a 16-bit PNG uses 1/16 of the
// range; dividing by 256 would leave it nearly black). Throws InputError
// naming the file when it does not decode or has another depth.
GrayImage LoadGrayImage(const std::string& path);

}  // namespace twintag::tagdb
