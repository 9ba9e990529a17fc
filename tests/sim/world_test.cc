#include "twintag/sim/world.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/config.h"
#include "twintag/common/errors.h"

namespace twintag::sim {
namespace {

namespace fs = std::filesystem;
using twintag::testing::SourceDir;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

// Every bundled world, and each of its variants, must parse.
TEST(World, BundledWorldsAndVariantsParse) {
  int worlds = 0;
  for (const auto& entry : fs::directory_iterator(SourceDir() + "/data/worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string path = entry.path().string();
    const World world = ReadWorld(path);
    EXPECT_FALSE(world.robot.path.empty()) << path;
    EXPECT_FALSE(world.boxes.empty()) << path;
    const ConfigNode root = ConfigNode::LoadFile(path);
    if (root.Has("variants")) {
      for (const std::string& variant : root.Child("variants").Keys()) {
        EXPECT_NO_THROW(ReadWorld(path, variant)) << path << " variant " << variant;
      }
    }
    ++worlds;
  }
  EXPECT_GE(worlds, 3);
}

TEST(World, DefaultsAreThePapersSensors) {
  TempDir dir;
  WriteText(dir / "w.yaml",
            "format: twintag-world\nversion: 1\nname: w\nrobot: {start: [0, 0, 0], path: [[1, 0]]}\n");
  const World world = ReadWorld(dir / "w.yaml");
  EXPECT_EQ(world.laser.spec.beams, 541);  // SICK S300: 270 deg at 0.5 deg.
  EXPECT_NEAR(world.laser.spec.angle_min_rad, -135.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(world.laser.rate_hz, 12.5);
  EXPECT_DOUBLE_EQ(world.laser.spec.range_max_m, 30.0);
  EXPECT_EQ(world.camera.model.width, 1280);
  EXPECT_EQ(world.camera.model.height, 720);
}

TEST(World, ErrorsNameTheKeyAndLine) {
  TempDir dir;
  const std::string head = "format: twintag-world\nversion: 1\nname: w\n";
  const std::string robot = "robot: {start: [0, 0, 0], path: [[1, 0]]}\n";
  auto expect_error = [&](const std::string& text, const std::string& field,
                          const std::string& variant = "") {
    WriteText(dir / "w.yaml", text);
    try {
      ReadWorld(dir / "w.yaml", variant);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, field) << e.what();
    }
  };
  expect_error(head + robot + "lazer: {rate: 10}\n", "lazer");
  expect_error(head + robot + "laser: {rate: -1}\n", "laser.rate");
  expect_error(head + robot + "laser: {fov_deg: 270, increment_dg: 0.5}\n", "laser.increment_dg");
  expect_error(head + "robot: {start: [0, 0, 0], path: []}\n", "robot.path");
  expect_error(head + "robot: {drive: tank, start: [0, 0, 0], path: [[1, 0]]}\n", "robot.drive");
  expect_error(
      head + robot +
          "boxes:\n  - {center: [3, 0], size: [1, 1], tags: [{face: top, ids: [0], offsets: [0]}]}\n",
      "boxes[0].tags[0].face");
  expect_error(
      head + robot +
          "boxes:\n  - {center: [3, 0], size: [1, 1], tags: [{face: front, ids: [0, 1], offsets: [0]}]}\n",
      "boxes[0].tags[0].offsets");
  expect_error(head + robot +
                   "boxes:\n  - {name: a, center: [3, 0], size: [1, 1], tags: [{face: front, ids: [0, 0], "
                   "offsets: [0, 1]}]}\n",
               "boxes.a.tags");
  expect_error(head + robot +
                   "boxes:\n  - {name: a, center: [3, 0], size: [1, 1], tags: [{face: front, ids: [9999], "
                   "offsets: [0]}]}\n",
               "boxes.a.tags");
  expect_error(head + robot + "camera: {distortion: [0, -2, 0, 0, 0]}\n", "camera.distortion");
  expect_error(head + robot, "variants.fast", "fast");
  expect_error(head + robot + "camera: {rate: 1000}\n", "camera.rate");
  expect_error(head + robot + "laser: {increment_deg: 0.0001}\n", "laser.increment_deg");
  expect_error("format: twintag-world\nversion: 2\nname: w\n" + robot, "version");
}

TEST(World, VariantsOverrideOnlyWhatTheyName) {
  TempDir dir;
  WriteText(dir / "w.yaml",
            "format: twintag-world\nversion: 1\nname: w\nrobot: {start: [0, 0, 0], max_speed: 0.4, path: "
            "[[1, 0], [2, 0]]}\n"
            "camera: {rate: 4}\nvariants:\n  fast:\n    robot: {path: [[1, 0]]}\n    camera: {rate: 1}\n");
  const World full = ReadWorld(dir / "w.yaml");
  const World fast = ReadWorld(dir / "w.yaml", "fast");
  EXPECT_EQ(full.robot.path.size(), 2u);
  EXPECT_EQ(fast.robot.path.size(), 1u);
  EXPECT_DOUBLE_EQ(fast.robot.max_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(fast.camera.rate_hz, 1.0);
}

TEST(World, TagFramesFollowTheFace) {
  Box box;
  box.center = {2.0, 0.0};
  box.size = {1.0, 2.0};
  TagGroup group;
  group.face = BoxFace::kFront;
  group.ids = {0};
  group.offsets_m = {0.5};
  group.height_m = 0.6;
  const Eigen::Isometry3d map_from_tag = MapFromTag(box, group, 0);
  // The front face is at x = 2.5; z out of the face is +x; a viewer facing
  // it looks along -x, so their right (tag x) is +y.
  EXPECT_NEAR(map_from_tag.translation().x(), 2.502, 1e-9);
  EXPECT_NEAR(map_from_tag.translation().y(), 0.5, 1e-9);
  EXPECT_NEAR(map_from_tag.translation().z(), 0.6, 1e-9);
  EXPECT_TRUE(map_from_tag.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(map_from_tag.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(map_from_tag.linear().col(1).isApprox(Eigen::Vector3d::UnitZ()));
}

}  // namespace
}  // namespace twintag::sim
