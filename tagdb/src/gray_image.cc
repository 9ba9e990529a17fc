#include "twintag/tagdb/gray_image.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/errors.h"
#include "twintag/common/files.h"

namespace twintag::tagdb {

GrayImage LoadGrayImage(const std::string& path) {
  if (!IsRegularFile(path)) throw InputError({path, 0, ""}, "no such image file");
  cv::Mat image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (image.empty()) throw InputError({path, 0, ""}, "not an image OpenCV can decode");
  GrayImage out;
  out.source_channels = image.channels();
  if (image.depth() == CV_16U) {
    out.source_bits = 16;
  } else if (image.depth() != CV_8U) {
    throw InputError({path, 0, ""}, "unsupported pixel depth (8- or 16-bit images only)");
  }
  if (image.channels() == 3) {
    cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() != 1) {
    throw InputError({path, 0, ""}, "unsupported channel count " + std::to_string(image.channels()));
  }
  if (image.depth() == CV_16U) {
    double max_value = 0.0;
    cv::minMaxLoc(image, nullptr, &max_value);
    image.convertTo(image, CV_8U, max_value > 0.0 ? 255.0 / max_value : 0.0);
  }
  out.width = image.cols;
  out.height = image.rows;
  out.pixels.resize(static_cast<size_t>(out.width) * out.height);
  for (int row = 0; row < out.height; ++row) {
    std::copy_n(image.ptr<uint8_t>(row), out.width,
                out.pixels.begin() + static_cast<size_t>(row) * out.width);
  }
  return out;
}

}  // namespace twintag::tagdb
