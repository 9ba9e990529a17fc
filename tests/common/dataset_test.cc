#include "twintag/common/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "testing/temp_dir.h"

namespace twintag {
namespace {

using twintag::testing::ReadText;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

DatasetInfo ExampleInfo() {
  DatasetInfo info;
  info.name = "example";
  info.drive = DriveType::kOmni;
  info.laser.base_from_laser = {0.2, 0.0, 0.0};
  info.laser.height_m = 0.3;
  info.laser.angle_min_rad = -1.0;
  info.laser.angle_increment_rad = 0.5;
  info.laser.beams = 5;
  info.laser.range_min_m = 0.05;
  info.laser.range_max_m = 30.0;
  CameraMount mount;
  mount.base_from_camera.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  info.camera = mount;
  info.tags = TagSpec{"tag36h11", 0.16};
  return info;
}

TEST(Dataset, InfoRoundTrips) {
  TempDir dir;
  WriteDatasetInfo(dir / "dataset.yaml", ExampleInfo());
  const DatasetInfo read = ReadDatasetInfo(dir / "dataset.yaml");
  EXPECT_EQ(read.name, "example");
  EXPECT_EQ(read.drive, DriveType::kOmni);
  EXPECT_EQ(read.laser.beams, 5);
  EXPECT_DOUBLE_EQ(read.laser.angle_increment_rad, 0.5);
  ASSERT_TRUE(read.camera.has_value());
  EXPECT_NEAR(read.camera->base_from_camera.translation().z(), 0.5, 1e-12);
  ASSERT_TRUE(read.tags.has_value());
  EXPECT_DOUBLE_EQ(read.tags->size_m, 0.16);
}

TEST(Dataset, TablesRoundTripIncludingInfAndNan) {
  TempDir dir;
  const std::vector<OdomSample> odometry{{0.0, {0, 0, 0}}, {0.02, {0.01, -0.002, 0.003}}};
  WriteOdometry(dir / "odom.csv", odometry);
  const auto odom_read = ReadOdometry(dir / "odom.csv");
  ASSERT_EQ(odom_read.size(), 2u);
  EXPECT_NEAR(odom_read[1].odom_from_base.y, -0.002, 1e-9);

  Scan scan;
  scan.t = 0.08;
  scan.ranges_m = {1.0f, INFINITY, NAN, 2.5f, 0.06f};
  WriteScans(dir / "scans.csv", {scan}, 5);
  const auto scans = ReadScans(dir / "scans.csv", 5);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_TRUE(std::isinf(scans[0].ranges_m[1]));
  EXPECT_TRUE(std::isnan(scans[0].ranges_m[2]));
  EXPECT_NEAR(scans[0].ranges_m[3], 2.5, 1e-4);
}

TEST(Dataset, WrongBeamCountNamesLine) {
  TempDir dir;
  WriteText(dir / "scans.csv", "t,r0,r1,r2\n0,1,2,3\n0.1,1,2\n");
  try {
    ReadScans(dir / "scans.csv", 3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_NE(std::string(e.what()).find("expected 4 columns, got 3"), std::string::npos);
  }
  // A header for a different beam count is caught before any row.
  EXPECT_THROW(ReadScans(dir / "scans.csv", 5), InputError);
}

TEST(Dataset, RejectsNegativeRangesNonNumbersAndBackwardTime) {
  TempDir dir;
  WriteText(dir / "a.csv", "t,r0\n0,-1\n");
  EXPECT_THROW(ReadScans(dir / "a.csv", 1), InputError);
  WriteText(dir / "b.csv", "t,r0\n0,abc\n");
  EXPECT_THROW(ReadScans(dir / "b.csv", 1), InputError);
  WriteText(dir / "odom.csv", "t,x,y,yaw\n1,0,0,0\n0.5,0,0,0\n");
  try {
    ReadOdometry(dir / "odom.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().field, "t");
  }
  WriteText(dir / "nan.csv", "t,x,y,yaw\n1,nan,0,0\n");
  EXPECT_THROW(ReadOdometry(dir / "nan.csv"), InputError);
}

TEST(Dataset, InfoErrorsNameTheKey) {
  TempDir dir;
  WriteDatasetInfo(dir / "d.yaml", ExampleInfo());
  const std::string good = ReadText(dir / "d.yaml");
  auto expect_field = [&](const std::string& text, const std::string& field) {
    WriteText(dir / "bad.yaml", text);
    try {
      ReadDatasetInfo(dir / "bad.yaml");
      ADD_FAILURE() << "no error for field " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, field) << e.what();
    }
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expect_field(replace("version: 1", "version: 2"), "version");
  expect_field(replace("beams: 5", "beams: 0"), "laser.beams");
  expect_field(replace("drive: omni", "drive: tank"), "robot.drive");
  expect_field(replace("height: 0.3", "hieght: 0.3"), "laser.height");
  expect_field(good + "extra: 1\n", "extra");
  expect_field(replace("size: 0.16", "size: -0.16"), "tags.size");
}

TEST(Dataset, ImageIndexChecksFiles) {
  TempDir dir;
  WriteText(dir / "images.csv", "t,file\n0.5,images/a.png\n");
  EXPECT_NO_THROW(ReadImageIndex(dir / "images.csv", dir.path(), /*check_files=*/false));
  try {
    ReadImageIndex(dir / "images.csv", dir.path(), /*check_files=*/true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().field, "file");
  }
}

TEST(Trajectory, TumRoundTripAndInterpolation) {
  TempDir dir;
  const std::vector<TimedPose2> poses{{0.0, {0, 0, 0}}, {1.0, {1.0, 2.0, 0.5}}};
  WriteTum(dir / "t.tum", poses);
  const auto read = ReadTum(dir / "t.tum");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_NEAR(Pose2::FromIsometry3(read[1].pose).yaw, 0.5, 1e-8);
  const auto mid = InterpolatePose(poses, 0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->y, 1.0, 1e-12);
  EXPECT_FALSE(InterpolatePose(poses, 1.5).has_value());
  // A gap wider than allowed (a piece of the recording kept out of the map).
  EXPECT_FALSE(InterpolatePose(poses, 0.5, 0.9).has_value());
  EXPECT_TRUE(InterpolatePose(poses, 0.5, 1.1).has_value());
  WriteText(dir / "bad.tum", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0\n");
  EXPECT_THROW(ReadTum(dir / "bad.tum"), InputError);
}

// Motion-capture exports (EuRoC / ASL): nanoseconds, commas, a header.
TEST(Trajectory, PoseTrackReadsTumAndAslCsv) {
  TempDir dir;
  WriteText(dir / "body.csv",
            "timestamp [ns],x,y,z,qx,qy,qz,qw\n1606153863362296104,1,2,3,0,0,0,1\n"
            "1606153863412387371,1.1,2,3,0,0,0.0499792,0.9987503\n");
  const auto csv = ReadPoseTrack(dir / "body.csv");
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_NEAR(csv[0].t, 1606153863.362296, 1e-5);
  const auto mid = InterpolatePose3(csv, 0.5 * (csv[0].t + csv[1].t), 0.1);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->translation().x(), 1.05, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->linear()).angle(), 0.05, 1e-5);
  EXPECT_FALSE(InterpolatePose3(csv, csv[0].t + 0.01, 0.01).has_value());  // The samples are 50 ms apart.
  EXPECT_FALSE(InterpolatePose3(csv, csv[1].t + 1.0, 0.1).has_value());
  WriteText(dir / "t.tum", "10 1 2 3 0 0 0 1\n");
  EXPECT_EQ(ReadPoseTrack(dir / "t.tum").size(), 1u);
  WriteText(dir / "bad.csv", "timestamp [ns],x,y,z,qx,qy,qz,qw\n1,1,2,3,0,0,0,1\n2,1,2,x,0,0,0,1\n");
  try {
    ReadPoseTrack(dir / "bad.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().field, "z");
  }
}

}  // namespace
}  // namespace twintag
