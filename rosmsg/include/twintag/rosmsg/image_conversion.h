#pragma once
// sensor_msgs/Image and CompressedImage to image files, and back.
// ROS message types stay inside the module.

#include <opencv2/core.hpp>
#include <string>

#include "twintag/rosmsg/messages.h"

namespace twintag::rosmsg {

// The encodings a dataset image can carry (PNG 8-bit gray / BGR, 16-bit gray).
// Returns an empty matrix and sets *why for anything else or a malformed
// message (step, size); BGR for colour, so cv::imwrite keeps the colours.
cv::Mat ImageFromMessage(const Image& message, std::string* why);

// A cv::Mat (CV_8UC1, CV_8UC3 BGR, CV_16UC1) as a message with `encoding`
// mono8 / bgr8 / mono16.
void ImageToMessage(const cv::Mat& image, Image* message);

enum class CompressedFormat { kUnknown, kJpeg, kPng };
// From the bytes (magic number), not the free-text format field.
CompressedFormat DetectCompressedFormat(const std::vector<uint8_t>& data);
const char* FileExtension(CompressedFormat format);

// The image_transport "compressed" format string for a file's bytes.
std::string CompressedFormatString(CompressedFormat format, int channels);

}  // namespace twintag::rosmsg
