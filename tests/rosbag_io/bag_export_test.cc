// `twintag export rosbag` -> `twintag import rosbag` gives back the dataset;
// Debian's `rosbag info` reads what twintag writes.

#include "twintag/rosbag_io/bag_export.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "bag_fixture.h"
#include "testing/round_trip.h"
#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/rosbag_io/bag_import.h"

namespace twintag::rosbag_io {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ExpectSameDataset;
using twintag::testing::ReadText;
using twintag::testing::TempDir;

class RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    twintag::testing::SimulateRoundTripRecording(dir_->path(), *dir_ / "sim");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
};
TempDir* RoundTrip::dir_ = nullptr;

TEST_F(RoundTrip, RawImages) {
  RosbagExportOptions options;
  options.progress = false;
  const RosbagExportSummary s = ExportRosbag(*dir_ / "sim", *dir_ / "raw.bag", options);
  EXPECT_GT(s.bytes, 0);
  RosbagImportOptions import;
  import.progress = false;
  const RosbagImportSummary back = ImportRosbag(*dir_ / "raw.bag", *dir_ / "raw", import);
  EXPECT_EQ(back.image_encoding, "mono8");
  EXPECT_EQ(back.groundtruth_topic, "/ground_truth");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "raw");
}

TEST_F(RoundTrip, CompressedImagesDecodeToTheSamePixels) {
  RosbagExportOptions options;
  options.progress = false;
  options.compressed_images = true;
  options.compression = BagCompression::kLz4;
  ExportRosbag(*dir_ / "sim", *dir_ / "compressed.bag", options);
  RosbagImportOptions import;
  import.progress = false;
  const RosbagImportSummary back = ImportRosbag(*dir_ / "compressed.bag", *dir_ / "compressed", import);
  EXPECT_EQ(back.image_topic, "/camera/image_raw/compressed");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "compressed");
}

TEST_F(RoundTrip, DebiansRosbagInfoReadsWhatTwintagWrites) {
  if (!fs::exists("/usr/bin/rosbag"))
    GTEST_SKIP() << "Debian's rosbag tool (python3-rosbag) is not installed";
  RosbagExportOptions options;
  options.progress = false;
  ExportRosbag(*dir_ / "sim", *dir_ / "info.bag", options);
  // Debian's ROS tools run under /usr/bin/python3, whatever python3 is first on PATH.
  const auto info =
      twintag::testing::RunCommand("/usr/bin/python3 /usr/bin/rosbag info '" + (*dir_ / "info.bag") + "'");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  const std::string& out = info.output;
  for (const char* topic :
       {"/scan", "/odom", "/tf", "/tf_static", "/camera/image_raw", "/camera/camera_info", "/ground_truth"}) {
    EXPECT_NE(out.find(topic), std::string::npos) << topic << "\n" << out;
  }
}

TEST_F(RoundTrip, AnExistingBagIsKeptWithoutOverwrite) {
  twintag::testing::WriteText(*dir_ / "keep.bag", "mine");
  RosbagExportOptions options;
  options.progress = false;
  EXPECT_THROW(ExportRosbag(*dir_ / "sim", *dir_ / "keep.bag", options), InputError);
  EXPECT_EQ(ReadText(*dir_ / "keep.bag"), "mine");
  EXPECT_FALSE(fs::exists(*dir_ / "keep.bag.partial"));
}

}  // namespace
}  // namespace twintag::rosbag_io
