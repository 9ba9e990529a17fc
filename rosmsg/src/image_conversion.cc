#include "twintag/rosmsg/image_conversion.h"

#include <cstring>
#include <opencv2/imgproc.hpp>

namespace twintag::rosmsg {

namespace {

struct EncodingInfo {
  int type = -1;
  bool rgb = false;
};

EncodingInfo Lookup(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return {CV_8UC1, false};
  if (encoding == "bgr8" || encoding == "8UC3") return {CV_8UC3, false};
  if (encoding == "rgb8") return {CV_8UC3, true};
  if (encoding == "mono16" || encoding == "16UC1") return {CV_16UC1, false};
  return {};
}

}  // namespace

cv::Mat ImageFromMessage(const Image& message, std::string* why) {
  const EncodingInfo info = Lookup(message.encoding);
  if (info.type < 0) {
    *why = "unsupported encoding '" + message.encoding + "' (supported: mono8, bgr8, rgb8, mono16)";
    return {};
  }
  const int width = static_cast<int>(message.width), height = static_cast<int>(message.height);
  if (message.width == 0 || message.height == 0 || message.width > 100000 || message.height > 100000) {
    *why = "image size " + std::to_string(message.width) + " x " + std::to_string(message.height);
    return {};
  }
  const size_t row_bytes = static_cast<size_t>(width) * CV_ELEM_SIZE(info.type);
  if (message.step < row_bytes) {
    *why = "step " + std::to_string(message.step) + " is shorter than a row (" + std::to_string(row_bytes) +
           " bytes)";
    return {};
  }
  if (message.data.size() < static_cast<size_t>(message.step) * height) {
    *why = "data holds " + std::to_string(message.data.size()) + " bytes, step x height is " +
           std::to_string(static_cast<size_t>(message.step) * height);
    return {};
  }
  cv::Mat image(height, width, info.type);
  for (int r = 0; r < height; ++r) {
    std::memcpy(image.ptr(r), message.data.data() + static_cast<size_t>(r) * message.step, row_bytes);
  }
  if (info.type == CV_16UC1 && message.is_bigendian) {
    for (int r = 0; r < height; ++r) {
      uint16_t* row = image.ptr<uint16_t>(r);
      for (int c = 0; c < width; ++c) row[c] = static_cast<uint16_t>((row[c] >> 8) | (row[c] << 8));
    }
  }
  if (info.rgb) cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
  return image;
}

void ImageToMessage(const cv::Mat& image, Image* message) {
  message->height = static_cast<uint32_t>(image.rows);
  message->width = static_cast<uint32_t>(image.cols);
  message->encoding = image.type() == CV_16UC1 ? "mono16" : image.channels() == 3 ? "bgr8" : "mono8";
  message->is_bigendian = 0;
  const size_t row_bytes = static_cast<size_t>(image.cols) * image.elemSize();
  message->step = static_cast<uint32_t>(row_bytes);
  message->data.resize(row_bytes * image.rows);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(message->data.data() + r * row_bytes, image.ptr(r), row_bytes);
}

CompressedFormat DetectCompressedFormat(const std::vector<uint8_t>& data) {
  if (data.size() >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF)
    return CompressedFormat::kJpeg;
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (data.size() >= 8 && std::memcmp(data.data(), kPng, 8) == 0) return CompressedFormat::kPng;
  return CompressedFormat::kUnknown;
}

const char* FileExtension(CompressedFormat format) {
  return format == CompressedFormat::kPng ? "png" : "jpg";
}

std::string CompressedFormatString(CompressedFormat format, int channels) {
  const std::string encoding = channels == 1 ? "mono8" : "bgr8";
  return encoding + "; " + (format == CompressedFormat::kPng ? "png" : "jpeg") + " compressed " + encoding;
}

}  // namespace twintag::rosmsg
