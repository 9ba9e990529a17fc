#include "testing/round_trip.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"

namespace twintag::testing {

namespace {

constexpr double kPoseTolerance = 1e-9;

// Kept small: ctest runs each test in its own process.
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

}  // namespace

void SimulateRoundTripRecording(const std::string& work_dir, const std::string& out) {
  const std::string world = work_dir + "/round_trip_world.yaml";
  WriteText(world, kRoundTripWorld);
  const auto sim =
      RunCommand("'" + TwintagBinary() + "' simulate '" + world + "' --out '" + out + "' --quiet");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
}

void ExpectSameDataset(const std::string& original_dir, const std::string& copy_dir) {
  EXPECT_EQ(ReadText(original_dir + "/scans.csv"),
            ReadText(copy_dir + "/scans.csv"));  // Ranges bit-identical.
  EXPECT_EQ(ReadText(original_dir + "/odom.csv"), ReadText(copy_dir + "/odom.csv"));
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
  ASSERT_GT(a.images.size(), 0u);
  for (size_t i = 0; i < a.images.size(); ++i) {
    ASSERT_EQ(a.images[i].t, b.images[i].t);
    const cv::Mat pa = cv::imread(a.PathOf(a.images[i].file), cv::IMREAD_UNCHANGED);
    const cv::Mat pb = cv::imread(b.PathOf(b.images[i].file), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(pa.size(), pb.size());
    ASSERT_EQ(pa.type(), pb.type());
    ASSERT_EQ(cv::norm(pa, pb, cv::NORM_INF), 0.0) << a.images[i].file;  // Pixel-identical.
  }
}

}  // namespace twintag::testing
