// `twintag export rosbag` -> `twintag import rosbag` gives back the dataset;
// Debian's `rosbag info` reads what twintag writes.

#include "twintag/rosbag_io/bag_export.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bag_fixture.h"
#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/rosbag_io/bag_import.h"

namespace twintag::rosbag_io {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::TempDir;

constexpr double kPoseTolerance = 1e-9;

// A few seconds in a small room with a tag pair in view: scans, odometry,
// rendered images and the ground truth (ctest runs each test in its own
// process, so the recording is kept small).
const char* kRoundTripWorld = R"(format: twintag-world
version: 1
name: roundtrip
tags: {family: tag36h11, size: 0.16}
walls: [{points: [[0, 0], [6, 0], [6, 5], [0, 5]], closed: true, height: 3}]
boxes:
  - {name: a, center: [4, 2.5], size: [0.4, 1.6], height: 1.5,
     tags: [{face: back, ids: [1, 2], offsets: [-0.3, 0.3], height: 0.6}]}
robot:
  drive: diff
  start: [1.5, 2.5, 0.0]
  max_speed: 0.5
  path:
    - {to: [2.3, 2.5], yaw_deg: 0, stop: 1}
laser: {rate: 12.5}
camera: {rate: 3}
)";

class RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    twintag::testing::WriteText(*dir_ / "world.yaml", kRoundTripWorld);
    const auto sim =
        twintag::testing::RunCommand("'" + twintag::testing::TwintagBinary() + "' simulate '" +
                                     (*dir_ / "world.yaml") + "' --out '" + (*dir_ / "sim") + "' --quiet");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
};
TempDir* RoundTrip::dir_ = nullptr;

void ExpectSameDataset(const std::string& original_dir, const std::string& copy_dir) {
  EXPECT_EQ(ReadText(original_dir + "/scans.csv"),
            ReadText(copy_dir + "/scans.csv"));  // Ranges bit-identical.
  EXPECT_EQ(ReadText(original_dir + "/odom.csv"), ReadText(copy_dir + "/odom.csv"));
  EXPECT_EQ(ReadText(original_dir + "/images.csv").size() > 0, true);
  const Dataset a = Dataset::Load(original_dir), b = Dataset::Load(copy_dir);
  EXPECT_EQ(a.info.laser.beams, b.info.laser.beams);
  EXPECT_EQ(a.info.laser.angle_min_rad, b.info.laser.angle_min_rad);
  EXPECT_EQ(a.info.laser.angle_increment_rad, b.info.laser.angle_increment_rad);
  EXPECT_NEAR(a.info.laser.base_from_laser.x, b.info.laser.base_from_laser.x, kPoseTolerance);
  EXPECT_NEAR(a.info.laser.height_m, b.info.laser.height_m, kPoseTolerance);
  ASSERT_TRUE(b.info.camera.has_value());
  EXPECT_TRUE(a.info.camera->base_from_camera.isApprox(b.info.camera->base_from_camera, kPoseTolerance));
  EXPECT_EQ(a.camera->fx, b.camera->fx);
  EXPECT_EQ(a.camera->distortion, b.camera->distortion);
  ASSERT_TRUE(b.groundtruth.has_value());
  ASSERT_EQ(a.groundtruth->size(), b.groundtruth->size());
  for (size_t i = 0; i < a.groundtruth->size(); ++i) {
    ASSERT_TRUE((*a.groundtruth)[i].pose.isApprox((*b.groundtruth)[i].pose, 1e-8)) << i;
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (size_t i = 0; i < a.images.size(); ++i) {
    ASSERT_EQ(a.images[i].t, b.images[i].t);
    const cv::Mat pa = cv::imread(a.PathOf(a.images[i].file), cv::IMREAD_UNCHANGED);
    const cv::Mat pb = cv::imread(b.PathOf(b.images[i].file), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_EQ(pa.type(), pb.type());
    ASSERT_EQ(cv::norm(pa, pb, cv::NORM_INF), 0.0) << a.images[i].file;  // Pixel-identical.
  }
}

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
