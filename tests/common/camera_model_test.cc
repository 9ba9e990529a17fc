#include "twintag/common/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/temp_dir.h"

namespace twintag {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

CameraModel C920Like() {
  CameraModel camera = CameraFromDiagonalFov(1280, 720, 78.0 * M_PI / 180.0);
  camera.distortion = {0.09, -0.20, 0.0008, -0.0005, 0.08};
  return camera;
}

TEST(CameraModel, DiagonalFovGivesTheC920Focal) {
  const CameraModel camera = CameraFromDiagonalFov(1280, 720, 78.0 * M_PI / 180.0);
  EXPECT_NEAR(camera.fx, 906.8, 0.1);
  EXPECT_DOUBLE_EQ(camera.cx, 639.5);
}

TEST(CameraModel, UnprojectInvertsProjectOverTheImage) {
  const CameraModel camera = C920Like();
  for (int y = 0; y < camera.height; y += 37) {
    for (int x = 0; x < camera.width; x += 41) {
      const auto ray = camera.Unproject(Eigen::Vector2d(x, y));
      ASSERT_TRUE(ray.has_value());
      const auto pixel = camera.Project(*ray * 3.0);
      ASSERT_TRUE(pixel.has_value());
      EXPECT_NEAR(pixel->x(), x, 1e-7);
      EXPECT_NEAR(pixel->y(), y, 1e-7);
    }
  }
}

TEST(CameraModel, PointsBehindAreNotProjected) {
  EXPECT_FALSE(C920Like().Project(Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(CameraModel, YamlRoundTrip) {
  TempDir dir;
  const CameraModel camera = C920Like();
  WriteCameraYaml(dir / "camera.yaml", camera);
  const CameraModel read = ReadCameraYaml(dir / "camera.yaml");
  EXPECT_EQ(read.width, 1280);
  EXPECT_NEAR(read.fx, camera.fx, 1e-9);
  EXPECT_NEAR(read.distortion[4], 0.08, 1e-12);
}

TEST(CameraModel, WrongMatrixSizeAndModelAreErrors) {
  TempDir dir;
  WriteText(
      dir / "bad.yaml",
      "image_width: 640\nimage_height: 480\ncamera_name: c\n"
      "camera_matrix: {rows: 2, cols: 3, data: [1, 0, 1, 0, 1, 1]}\n"
      "distortion_model: plumb_bob\ndistortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n");
  try {
    ReadCameraYaml(dir / "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().field, "camera_matrix.rows");
    EXPECT_EQ(e.location().line, 4);
  }
  WriteText(
      dir / "fisheye.yaml",
      "image_width: 640\nimage_height: 480\ncamera_name: c\n"
      "camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 500, 240, 0, 0, 1]}\n"
      "distortion_model: equidistant\ndistortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}\n");
  EXPECT_THROW(ReadCameraYaml(dir / "fisheye.yaml"), InputError);
}

}  // namespace
}  // namespace twintag
