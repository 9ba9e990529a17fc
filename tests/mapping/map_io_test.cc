#include "twintag/mapping/map_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::SharedDataDir;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

TEST(MapIo, TrinaryRoundTripKeepsCellsAndOrigin) {
  TempDir dir;
  OccupancyGrid grid(4, 3, 0.05, Pose2(-1.0, 2.0, 0.0));
  grid.set(0, 0, kOccupied);  // Bottom-left cell.
  grid.set(3, 2, kFree);      // Top-right cell.
  WriteMap(dir / "map.yaml", grid);
  EXPECT_TRUE(fs::exists(dir / "map.pgm"));
  MapMetadata metadata;
  const OccupancyGrid read = ReadMap(dir / "map.yaml", &metadata);
  EXPECT_EQ(metadata.image, "map.pgm");
  ASSERT_EQ(read.width(), 4);
  ASSERT_EQ(read.height(), 3);
  EXPECT_DOUBLE_EQ(read.origin().x, -1.0);
  EXPECT_EQ(read.at(0, 0), kOccupied);
  EXPECT_EQ(read.at(3, 2), kFree);
  EXPECT_EQ(read.at(1, 1), kUnknown);
  // PGM row 0 is the top of the map: the occupied bottom-left cell is the
  // first byte of the last row.
  const std::string pgm = ReadText(dir / "map.pgm");
  EXPECT_EQ(static_cast<unsigned char>(pgm[pgm.size() - 4]), 0);
  EXPECT_EQ(static_cast<unsigned char>(pgm[pgm.size() - 12 + 3]), 254);
}

TEST(MapIo, CellLookupUsesTheLowerLeftOrigin) {
  const OccupancyGrid grid(10, 10, 0.1, Pose2(1.0, 1.0, 0.0));
  EXPECT_EQ(grid.CellOf({1.05, 1.05}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(grid.CellOf({1.95, 1.25}), Eigen::Vector2i(9, 2));
  EXPECT_NEAR(grid.CenterOf(0, 0).x(), 1.05, 1e-12);
}

TEST(MapIo, PgmSizeDisagreeingWithHeaderIsAnError) {
  TempDir dir;
  WriteText(dir / "map.yaml",
            "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  WriteText(dir / "map.pgm", std::string("P5\n4 3\n255\n") + std::string(10, '\xfe'));
  try {
    ReadMap(dir / "map.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, dir / "map.pgm");
    EXPECT_NE(std::string(e.what()).find("header says 4 x 3"), std::string::npos) << e.what();
  }
  WriteText(dir / "map.pgm", "GIF89a....");
  EXPECT_THROW(ReadMap(dir / "map.yaml"), InputError);
}

TEST(MapIo, YamlErrorsNameTheKey) {
  TempDir dir;
  WriteText(dir / "map.pgm", std::string("P5\n1 1\n255\n") + '\xfe');
  auto expect_field = [&](const std::string& yaml, const std::string& field) {
    WriteText(dir / "map.yaml", yaml);
    try {
      ReadMap(dir / "map.yaml");
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, field) << e.what();
    }
  };
  expect_field("image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "resolution");
  expect_field("image: map.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n", "resolution");
  expect_field("image: map.pgm\nresolution: 0.05\norigin: [0, 0]\n", "origin");
  expect_field("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n", "mode");
  expect_field("image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_tresh: 0.2\n", "free_tresh");
  expect_field("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", "image");
}

// The map folder's odometry.yaml: written and read back; bad files name
// the key.
TEST(MapIo, OdometryCalibrationRoundTripAndErrors) {
  TempDir dir;
  const std::string path = dir / "odometry.yaml";
  WriteOdometryCalibration(path, {0.9927, 11.3, {}});
  const OdometryCalibration c = ReadOdometryCalibration(path);
  EXPECT_NEAR(c.distance_scale, 0.9927, 1e-9);
  EXPECT_NEAR(c.calibrated_travel_m, 11.3, 1e-9);
  EXPECT_FALSE(c.noise.known());  // Too few segments: not written.
  OdometryNoise noise;
  noise.along_per_sqrt_m = 0.0189;
  noise.lateral_per_sqrt_m = 0.0024;
  noise.yaw_per_sqrt_m = 0.0051;
  noise.yaw_per_sqrt_rad = 0.0908;
  noise.segments = 12;
  WriteOdometryCalibration(path, {0.9927, 11.3, noise});
  const OdometryCalibration with_noise = ReadOdometryCalibration(path);
  EXPECT_NEAR(with_noise.noise.along_per_sqrt_m, 0.0189, 1e-9);
  EXPECT_NEAR(with_noise.noise.lateral_per_sqrt_m, 0.0024, 1e-9);
  EXPECT_NEAR(with_noise.noise.yaw_per_sqrt_m, 0.0051, 1e-9);
  EXPECT_NEAR(with_noise.noise.yaw_per_sqrt_rad, 0.0908, 1e-9);
  EXPECT_EQ(with_noise.noise.segments, 12);
  auto expect_field = [&](const std::string& yaml, const std::string& field) {
    WriteText(path, yaml);
    try {
      ReadOdometryCalibration(path);
      ADD_FAILURE() << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, field) << e.what();
      EXPECT_EQ(e.location().file, path) << e.what();
    }
  };
  const std::string head = "format: twintag-odometry\nversion: 1\n";
  expect_field(head + "distance_scale: 1.5\n", "distance_scale");
  expect_field(head + "distance_scale: 1.0\ncalibrated_travel_m: -1\n", "calibrated_travel_m");
  expect_field(head + "distance_scale: 1.0\nwheel_base: 0.5\n", "wheel_base");
  const std::string noise_head = head + "distance_scale: 1.0\nnoise: {";
  expect_field(
      noise_head + "along_per_sqrt_m: 0, lateral_per_sqrt_m: 0, yaw_per_sqrt_m: 0, yaw_per_sqrt_rad: 0}\n",
      "noise.along_per_sqrt_m");
  expect_field(
      noise_head +
          "along_per_sqrt_m: 0.02, lateral_per_sqrt_m: -1, yaw_per_sqrt_m: 0, yaw_per_sqrt_rad: 0}\n",
      "noise.lateral_per_sqrt_m");
  expect_field(noise_head + "along_per_sqrt_m: 0.02, lateral_per_sqrt_m: 0, yaw_per_sqrt_m: 0}\n",
               "noise.yaw_per_sqrt_rad");
  expect_field(noise_head +
                   "along_per_sqrt_m: 0.02, lateral_per_sqrt_m: 0, yaw_per_sqrt_m: 0, yaw_per_sqrt_rad: 0, "
                   "slip: 1}\n",
               "noise.slip");
  expect_field("format: other\nversion: 1\ndistance_scale: 1.0\n", "format");
}

TEST(MapIo, ReadsTheRealRosMaps) {
  const std::string shared = SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real-map check skipped";
  int maps = 0;
  for (const auto& entry : fs::recursive_directory_iterator(shared + "/maps")) {
    if (entry.path().extension() != ".yaml") continue;
    const OccupancyGrid grid = ReadMap(entry.path().string());
    EXPECT_GT(grid.width(), 10) << entry.path();
    long occupied = 0, free = 0;
    for (int8_t v : grid.cells()) {
      occupied += v == kOccupied;
      free += v == kFree;
    }
    EXPECT_GT(occupied, 100) << entry.path();
    EXPECT_GT(free, 1000) << entry.path();
    ++maps;
  }
  EXPECT_GE(maps, 3);
}

}  // namespace
}  // namespace twintag::mapping
