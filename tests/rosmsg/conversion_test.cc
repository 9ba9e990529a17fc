#include <gtest/gtest.h>

#include "topic_selection.h"
#include "twintag/common/errors.h"
#include "twintag/rosmsg/camera_info_conversion.h"
#include "twintag/rosmsg/image_conversion.h"

namespace twintag::rosbag_io {
using namespace twintag::rosmsg;  // NOLINT: the conversions under test.
namespace {

rosmsg::CameraInfo Info(const std::string& model, std::vector<double> d) {
  rosmsg::CameraInfo info;
  info.width = 640;
  info.height = 480;
  info.k = {500.0, 0.0, 319.5, 0.0, 501.0, 239.5, 0.0, 0.0, 1.0};
  info.distortion_model = model;
  info.d = std::move(d);
  return info;
}

TEST(CameraInfoConversion, PlumbBobAndItsEquivalentsAreRead) {
  std::string why;
  const CameraModel plumb = CameraFromInfo(Info("plumb_bob", {0.1, -0.2, 0.001, 0.002, 0.03}), &why);
  EXPECT_EQ(why, "");
  EXPECT_DOUBLE_EQ(plumb.fy, 501.0);
  EXPECT_DOUBLE_EQ(plumb.distortion[4], 0.03);
  // rational_polynomial with k4..k6 = 0 is plumb_bob exactly.
  CameraFromInfo(Info("rational_polynomial", {0.1, -0.2, 0, 0, 0.03, 0, 0, 0}), &why);
  EXPECT_EQ(why, "");
  CameraFromInfo(Info("", {}), &why);  // Uncalibrated drivers: no model, no coefficients.
  EXPECT_EQ(why, "");
}

TEST(CameraInfoConversion, WhatACameraModelCannotHoldIsRefusedByName) {
  std::string why;
  CameraFromInfo(Info("equidistant", {0.1, 0.0, 0.0, 0.0}), &why);
  EXPECT_NE(why.find("equidistant"), std::string::npos);
  why.clear();
  CameraFromInfo(Info("rational_polynomial", {0.1, 0, 0, 0, 0, 0.5, 0, 0}), &why);
  EXPECT_NE(why.find("k4..k6"), std::string::npos);
  why.clear();
  rosmsg::CameraInfo zero = Info("plumb_bob", {0, 0, 0, 0, 0});
  zero.k = {};
  CameraFromInfo(zero, &why);
  EXPECT_NE(why.find("not calibrated"), std::string::npos);
  why.clear();
  rosmsg::CameraInfo binned = Info("plumb_bob", {0, 0, 0, 0, 0});
  binned.binning_x = 2;
  CameraFromInfo(binned, &why);
  EXPECT_NE(why.find("binning"), std::string::npos);
}

TEST(ImageConversion, EncodingsRowPaddingAndByteOrder) {
  rosmsg::Image m;
  m.width = 3;
  m.height = 2;
  m.encoding = "rgb8";
  m.step = 12;  // 9 bytes of pixels + 3 of padding per row.
  m.data = {1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 0, 0, 10, 11, 12, 13, 14, 15, 16, 17, 18, 0, 0, 0};
  std::string why;
  cv::Mat bgr = ImageFromMessage(m, &why);
  ASSERT_FALSE(bgr.empty()) << why;
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(18, 17, 16));
  m.encoding = "mono16";
  m.width = 2;
  m.step = 4;
  m.is_bigendian = 1;
  m.data = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  const cv::Mat deep = ImageFromMessage(m, &why);
  ASSERT_FALSE(deep.empty()) << why;
  EXPECT_EQ(deep.at<uint16_t>(0, 1), 0x0304);
  m.data.resize(5);  // Shorter than step x height.
  EXPECT_TRUE(ImageFromMessage(m, &why).empty());
  EXPECT_NE(why.find("bytes"), std::string::npos);
  m.encoding = "yuv422";
  EXPECT_TRUE(ImageFromMessage(m, &why).empty());
  EXPECT_NE(why.find("yuv422"), std::string::npos);
}

TEST(ImageConversion, CompressedDataIsRecognisedByItsBytes) {
  EXPECT_EQ(DetectCompressedFormat({0xFF, 0xD8, 0xFF, 0xE0}), CompressedFormat::kJpeg);
  EXPECT_EQ(DetectCompressedFormat({0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'}), CompressedFormat::kPng);
  EXPECT_EQ(DetectCompressedFormat({'B', 'M'}), CompressedFormat::kUnknown);
}

TEST(TopicSelection, ByTypeWhenUniqueRawOverCompressedAndTheImagesOwnCameraInfo) {
  const std::vector<BagTopic> topics = {{"/scan", kLaserScanType, 10, ""},
                                        {"/odom", kOdometryType, 10, ""},
                                        {"/tf", "tf2_msgs/TFMessage", 10, ""},
                                        {"/tf_static", "tf2_msgs/TFMessage", 1, ""},
                                        {"/front/image_raw", kImageType, 5, ""},
                                        {"/front/image_raw/compressed", kCompressedImageType, 5, ""},
                                        {"/front/camera_info", kCameraInfoType, 5, ""},
                                        {"/rear/camera_info", kCameraInfoType, 5, ""}};
  const TopicChoice c = ChooseTopics(topics, RosbagImportOptions(), "x.bag");
  EXPECT_EQ(c.scan, "/scan");
  EXPECT_EQ(c.odometry, "/odom");
  EXPECT_EQ(c.image, "/front/image_raw");
  EXPECT_FALSE(c.image_compressed);
  EXPECT_EQ(c.camera_info, "/front/camera_info");
  EXPECT_EQ(c.tf.size(), 2u);
  RosbagImportOptions compressed;
  compressed.image_topic = "/front/image_raw/compressed";
  const TopicChoice d = ChooseTopics(topics, compressed, "x.bag");
  EXPECT_TRUE(d.image_compressed);
  EXPECT_EQ(d.camera_info, "/front/camera_info");
  RosbagImportOptions by_tf;
  by_tf.odom_frame = "odom";
  EXPECT_EQ(ChooseTopics(topics, by_tf, "x.bag").odometry, "");
}

}  // namespace
}  // namespace twintag::rosbag_io
