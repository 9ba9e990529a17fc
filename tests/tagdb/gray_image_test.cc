#include "twintag/tagdb/gray_image.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::tagdb {
namespace {

TEST(GrayImage, ReadsEightAndSixteenBitGrayAndColour) {
  testing::TempDir dir;
  // A 12-bit sensor in a 16-bit PNG: scaled by its own largest value.
  cv::Mat deep(4, 6, CV_16UC1, cv::Scalar(1000));
  deep.at<uint16_t>(1, 2) = 4000;
  cv::imwrite(dir / "deep.png", deep);
  const GrayImage d = LoadGrayImage(dir / "deep.png");
  EXPECT_EQ(d.source_bits, 16);
  EXPECT_EQ(d.width, 6);
  EXPECT_EQ(d.height, 4);
  EXPECT_EQ(d.pixels[1 * 6 + 2], 255);
  EXPECT_NEAR(d.pixels[0], 64, 1);                       // 1000 / 4000 * 255.
  cv::Mat colour(4, 6, CV_8UC3, cv::Scalar(0, 0, 255));  // Pure red, BGR.
  cv::imwrite(dir / "red.jpg", colour);
  const GrayImage c = LoadGrayImage(dir / "red.jpg");
  EXPECT_EQ(c.source_channels, 3);
  EXPECT_NEAR(c.pixels[0], 76, 3);  // Luminance of red.
}

TEST(GrayImage, NamesTheFileItCannotRead) {
  testing::TempDir dir;
  testing::WriteText(dir / "text.png", "not an image");
  try {
    LoadGrayImage(dir / "text.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadGrayImage(dir / "missing.png"), InputError);
}

}  // namespace
}  // namespace twintag::tagdb
