#include "twintag/calib/camera_calibration.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calib/grid_rendering.h"
#include "testing/temp_dir.h"
#include "twintag/calib/board_detector.h"
#include "twintag/calib/calibration_report.h"

namespace twintag::calib {
namespace {

// Named tolerances, near what the tests measure (printed by each).
constexpr double kSyntheticFocalPx = 0.3;
constexpr double kSyntheticCentrePx = 0.3;
constexpr double kSyntheticRmsPx = 0.075;      // Measured 0.061 and 0.065.
constexpr double kRealRmsPx = 0.20;            // Measured 0.1896 on the 30 D435i frames.
constexpr int kRealMinTags = 1050;             // Measured 1057 of 1080.
constexpr double kRealLibraryRmsRatio = 0.75;  // X-junction rms / edge-corner rms (measured 0.69).

std::vector<BoardView> RenderedViews(const AprilGrid& grid, const CameraModel& camera) {
  const BoardDetector detector(grid, BoardDetectorOptions{});
  std::vector<BoardView> views;
  const double poses[][4] = {{1.2, 0.0, 0.0, 0.0},   {1.3, 0.5, 0.0, 0.3},  {1.3, -0.5, 0.1, -0.2},
                             {1.25, 0.0, 0.5, 1.0},  {1.3, 0.1, -0.5, 2.0}, {1.5, 0.3, 0.3, -1.0},
                             {1.1, -0.2, -0.3, 0.5}, {1.4, 0.6, -0.2, 2.5}};
  unsigned seed = 1;
  for (const auto& p : poses) {
    const Eigen::Isometry3d camera_from_grid = testing::LookAtGrid(grid, p[0], p[1], p[2], p[3]);
    testing::GridRenderOptions render;
    render.seed = seed++;
    const tagdb::GrayImage image = testing::RenderGrid(grid, camera, camera_from_grid, render);
    BoardView view = ToBoardView(detector.Detect(image), grid);
    view.file = "view" + std::to_string(seed);
    view.width = image.width;
    view.height = image.height;
    views.push_back(view);
  }
  return views;
}

TEST(CameraCalibration, RecoversTheRenderingCamera) {
  const AprilGrid grid;
  const CameraModel truth = testing::TestCamera();
  const std::vector<BoardView> views = RenderedViews(grid, truth);
  const CameraCalibrationSummary s = CalibrateCamera(views, CameraCalibrationOptions{});
  ASSERT_EQ(s.status, CalibrationStatus::kConverged) << s.message;
  std::printf("rendered: rms %.4f px, fx %.3f fy %.3f cx %.3f cy %.3f (truth %.1f %.1f %.1f %.1f)\n",
              s.rms_px, s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy, truth.fx, truth.fy, truth.cx,
              truth.cy);
  for (const ViewResidual& v : s.views) EXPECT_FALSE(v.rejected) << v.file << ": " << v.why;
  EXPECT_EQ(s.views_used, 8);
  EXPECT_LT(s.rms_px, kSyntheticRmsPx);
  EXPECT_NEAR(s.camera.fx, truth.fx, kSyntheticFocalPx);
  EXPECT_NEAR(s.camera.fy, truth.fy, kSyntheticFocalPx);
  EXPECT_NEAR(s.camera.cx, truth.cx, kSyntheticCentrePx);
  EXPECT_NEAR(s.camera.cy, truth.cy, kSyntheticCentrePx);
  // The covariance's sigmas are of the size of the errors, not zero.
  EXPECT_GT(s.stddev[0], 0.005);
  EXPECT_LT(s.stddev[0], kSyntheticFocalPx);
}

TEST(CameraCalibration, NamesViewsItCannotUse) {
  const AprilGrid grid;
  std::vector<BoardView> views = RenderedViews(grid, testing::TestCamera());
  views[2].corners.resize(8);  // Two tags only.
  // A view whose pixels were handed to the wrong corners fits nowhere.
  std::vector<BoardCorner>& shuffled = views[4].corners;
  for (size_t i = 0; i + 1 < shuffled.size(); i += 2) std::swap(shuffled[i].pixel, shuffled[i + 1].pixel);
  const CameraCalibrationSummary s = CalibrateCamera(views, CameraCalibrationOptions{});
  ASSERT_EQ(s.status, CalibrationStatus::kConverged) << s.message;
  EXPECT_TRUE(s.views[2].rejected);
  EXPECT_NE(s.views[2].why.find("8 corners"), std::string::npos) << s.views[2].why;
  EXPECT_TRUE(s.views[4].rejected) << s.views[4].rms_px;
  EXPECT_EQ(s.views_used, 6);
  EXPECT_LT(s.rms_px, kSyntheticRmsPx);
  const CameraCalibrationSummary none = CalibrateCamera({views[0], views[1]}, CameraCalibrationOptions{});
  EXPECT_EQ(none.status, CalibrationStatus::kTooFewViews);
}

// Corners only in the middle of the image leave the distortion out there
// to extrapolation: refused, naming the bare cells.
TEST(CameraCalibration, ViewsThatDoNotSpanTheImageAreRefused) {
  const AprilGrid grid;
  std::vector<BoardView> views = RenderedViews(grid, testing::TestCamera());
  const CameraCalibrationSummary full = CalibrateCamera(views, CameraCalibrationOptions{});
  ASSERT_EQ(full.status, CalibrationStatus::kConverged) << full.message;
  EXPECT_GE(full.coverage, 0.5);
  const Eigen::Vector2d centre(320.0, 240.0);
  for (BoardView& v : views) {
    for (BoardCorner& c : v.corners) c.pixel = centre + 0.3 * (c.pixel - centre);
  }
  const CameraCalibrationSummary s = CalibrateCamera(views, CameraCalibrationOptions{});
  EXPECT_EQ(s.status, CalibrationStatus::kPoorCoverage);
  EXPECT_EQ(s.coverage, 4.0 / 16.0);
  EXPECT_NE(s.message.find("4 of the image's 16 cells"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("x 0-160 y 0-120"), std::string::npos) << s.message;
  CameraCalibrationOptions lenient;
  lenient.min_coverage = 0.25;
  EXPECT_NE(CalibrateCamera(views, lenient).status, CalibrationStatus::kPoorCoverage);
}

std::vector<std::string> RealFrames(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// The real D435i frames of ../shared/data/aprilgrid-mocap.
TEST(CameraCalibration, RealAprilgridFrames) {
  const std::string shared = testing::SharedDataDir();
  if (shared.empty() || !std::filesystem::exists(shared + "/aprilgrid-mocap/cam0/data")) {
    GTEST_SKIP() << "../shared/data/aprilgrid-mocap is absent; real calibration check skipped";
  }
  const AprilGrid grid = ReadAprilGrid(shared + "/aprilgrid-mocap/aprilgrid.yaml");
  const std::vector<std::string> files = RealFrames(shared + "/aprilgrid-mocap/cam0/data");
  ASSERT_EQ(files.size(), 30u);
  BoardDetectionOptions detection;
  const std::vector<BoardView> views = DetectBoardViews(files, grid, detection);
  int tags = 0;
  for (const BoardView& v : views) tags += v.tags_found;
  const CameraCalibrationSummary s = CalibrateCamera(views, CameraCalibrationOptions{});
  ASSERT_EQ(s.status, CalibrationStatus::kConverged) << s.message;
  detection.board.x_junctions = false;
  const CameraCalibrationSummary library =
      CalibrateCamera(DetectBoardViews(files, grid, detection), CameraCalibrationOptions{});
  ASSERT_EQ(library.status, CalibrationStatus::kConverged) << library.message;
  std::printf(
      "D435i: %d tags of %zu; rms %.4f px (corners without X-junctions: %.4f px); fx %.2f fy %.2f cx %.2f cy "
      "%.2f\n",
      tags, 36 * files.size(), s.rms_px, library.rms_px, s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy);
  EXPECT_GE(tags, kRealMinTags);
  // Every tag the calibrated camera says was in view, in the frames that hold the whole board.
  int whole_board_views = 0;
  for (size_t v = 0; v < views.size(); ++v) {
    const ViewCoverage coverage = CheckViewCoverage(views[v], grid, s.camera, s.views[v].camera_from_grid);
    if (!coverage.whole_board_in_view) continue;
    ++whole_board_views;
    EXPECT_TRUE(coverage.missed_tags.empty()) << views[v].file << " missed " << coverage.missed_tags.size();
  }
  EXPECT_GE(whole_board_views, 26);  // Measured 26 of 30.
  EXPECT_EQ(s.views_used, 30);
  EXPECT_LT(s.rms_px, kRealRmsPx);
  EXPECT_LT(s.rms_px, kRealLibraryRmsRatio * library.rms_px);
}

}  // namespace
}  // namespace twintag::calib
