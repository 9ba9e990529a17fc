#include "twintag/common/image_times.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

constexpr double kNanosecondTolerance = 1e-9;

// The error's text, or "" when `read` does not throw InputError.
template <typename F>
std::string ErrorOf(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ImageTimes, ReadsADatasetIndexAndAEurocIndexByNameStem) {
  TempDir dir;
  WriteText(dir / "images.csv", "t,file\n0.05,images/000000.png\n0.25,images/000001.png\n");
  const auto dataset = ReadImageTimes(dir / "images.csv");
  EXPECT_EQ(dataset.size(), 2u);
  EXPECT_DOUBLE_EQ(ImageTime(dataset, "images.csv", "/elsewhere/000001.png"), 0.25);
  // EuRoC's '#' header, and yac's .png names for .jpg files: the stem decides.
  WriteText(dir / "data.csv", "#timestamp [ns],filename\n1606153907495166540,1606153907495166540.png\n");
  const auto euroc = ReadImageTimes(dir / "data.csv");
  EXPECT_NEAR(ImageTime(euroc, "data.csv", "cam0/data/1606153907495166540.jpg"), 1606153907.495166540,
              kNanosecondTolerance * 1606153907.0);
  const std::string missing = ErrorOf([&] { ImageTime(euroc, "data.csv", "cam0/data/other.jpg"); });
  EXPECT_NE(missing.find("other.jpg"), std::string::npos) << missing;
  EXPECT_NE(missing.find("data.csv"), std::string::npos) << missing;
}

TEST(ImageTimes, BadIndexesNameTheFileAndLine) {
  TempDir dir;
  WriteText(dir / "a.csv", "time,name\n1,x.png\n");
  EXPECT_NE(ErrorOf([&] { ReadImageTimes(dir / "a.csv"); }).find("a.csv:1"), std::string::npos);
  WriteText(dir / "b.csv", "t,file\n1,x.png\nlater,y.png\n");
  EXPECT_NE(ErrorOf([&] { ReadImageTimes(dir / "b.csv"); }).find("b.csv:3"), std::string::npos);
  WriteText(dir / "c.csv", "t,file\n1,x.png\n2,x.jpg\n");
  const std::string twice = ErrorOf([&] { ReadImageTimes(dir / "c.csv"); });
  EXPECT_NE(twice.find("c.csv:3"), std::string::npos) << twice;
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
  WriteText(dir / "d.csv", "");
  EXPECT_NE(ErrorOf([&] { ReadImageTimes(dir / "d.csv"); }).find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadImageTimes(dir / "none.csv"); }).find("none.csv"), std::string::npos);
}

// The real aprilgrid recording's data.csv gives every frame the time its
// name says.
TEST(ImageTimes, RealAprilgridIndexAgreesWithTheFileNames) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent";
  const std::string folder = shared + "/aprilgrid-mocap/cam0";
  const auto times = ReadImageTimes(folder + "/data.csv");
  int frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder + "/data")) {
    const double from_name = std::stod(entry.path().stem().string()) * 1e-9;
    EXPECT_NEAR(ImageTime(times, "data.csv", entry.path().string()), from_name, 1e-6);
    ++frames;
  }
  EXPECT_EQ(frames, 30);
}

}  // namespace
}  // namespace twintag
