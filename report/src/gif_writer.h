#pragma once
// An animated GIF encoder (GIF89a, one fixed 216-colour palette, LZW), for
// machines whose OpenCV has no video encoder. Frames are BGR, all one size.

#include <cstdint>
#include <ostream>
#include <vector>

namespace twintag::report {

class GifWriter {
 public:
  GifWriter(std::ostream& out, int width, int height, int delay_centiseconds);
  void AddFrame(const uint8_t* bgr, int stride_bytes);
  void Finish();

 private:
  std::ostream& out_;
  int width_;
  int height_;
  int delay_cs_;
};

}  // namespace twintag::report
