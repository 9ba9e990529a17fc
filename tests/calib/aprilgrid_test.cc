#include "twintag/calib/aprilgrid.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::calib {
namespace {

constexpr double kExactM = 1e-12;

TEST(AprilGrid, ReadsKalibrTargetFile) {
  testing::TempDir dir;
  testing::WriteText(dir / "grid.yaml",
                     "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 5\ntagSize: 0.088\ntagSpacing: 0.3\n");
  const AprilGrid grid = ReadAprilGrid(dir / "grid.yaml");
  EXPECT_EQ(grid.cols, 6);
  EXPECT_EQ(grid.rows, 5);
  EXPECT_EQ(grid.num_tags(), 30);
  EXPECT_EQ(grid.family, "tag36h11b2");
}

TEST(AprilGrid, RefusesOtherTargetsAndUnknownKeys) {
  testing::TempDir dir;
  testing::WriteText(dir / "checker.yaml",
                     "target_type: 'checkerboard'\ntargetCols: 6\ntargetRows: 7\nrowSpacingMeters: 0.06\n");
  try {
    ReadAprilGrid(dir / "checker.yaml");
    FAIL() << "a checkerboard was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkerboard"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checker.yaml"), std::string::npos) << e.what();
  }
  testing::WriteText(
      dir / "typo.yaml",
      "target_type: aprilgrid\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\ntagSpacin: 1\n");
  EXPECT_THROW(ReadAprilGrid(dir / "typo.yaml"), InputError);
  testing::WriteText(dir / "zero.yaml",
                     "target_type: aprilgrid\ntagCols: 0\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n");
  EXPECT_THROW(ReadAprilGrid(dir / "zero.yaml"), InputError);
}

// The layout yac's own detector writes for this grid (grid0/ of the
// aprilgrid-mocap data): tag 7, the second row's second tag.
TEST(AprilGrid, CornersFollowKalibrLayout) {
  const AprilGrid grid;  // 6 x 6, 0.088 m, 0.3.
  EXPECT_NEAR((grid.CornerInGrid(0, 1) - Eigen::Vector3d(0.088, 0.0, 0.0)).norm(), 0.0, kExactM);
  EXPECT_NEAR((grid.CornerInGrid(1, 0) - Eigen::Vector3d(0.1144, 0.0, 0.0)).norm(), 0.0, kExactM);
  EXPECT_NEAR((grid.CornerInGrid(6, 3) - Eigen::Vector3d(0.0, 0.2024, 0.0)).norm(), 0.0, kExactM);
  EXPECT_NEAR((grid.CornerInGrid(7, 2) - Eigen::Vector3d(0.2024, 0.2024, 0.0)).norm(), 0.0, kExactM);
  EXPECT_EQ(AprilGrid::CornerId(7, 2), 30);
}

}  // namespace
}  // namespace twintag::calib
