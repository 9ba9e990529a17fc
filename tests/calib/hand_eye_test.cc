#include "twintag/calib/hand_eye.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "calib/grid_rendering.h"
#include "testing/temp_dir.h"
#include "twintag/calib/board_detector.h"
#include "twintag/calib/camera_calibration.h"
#include "twintag/common/angles.h"

namespace twintag::calib {
namespace {

// Named tolerances near what the tests print.
constexpr double kSyntheticTranslationM = 0.0001;  // Measured 0.04 mm.
constexpr double kSyntheticRotationDeg = 0.02;     // Measured 0.0095 deg.
constexpr double kSyntheticPairDeg = 0.015;        // Measured 0.0098 deg.
constexpr double kRealPairRotationDeg = 0.27;      // Measured 0.238-0.243 (refined intrinsics).
constexpr double kRealAngleDeg = 0.10;             // Measured 0.089.
constexpr double kRealRmsPx = 0.90;                // Measured 0.851.

TEST(HandEye, RecoversTheMountingOfARenderedRig) {
  const AprilGrid grid;
  const CameraModel camera = testing::TestCamera();
  const Eigen::Isometry3d base_from_camera = testing::RigPose(0.10, 0.02, -0.09, 0.3, -1.2, 2.0);
  std::vector<BoardView> views;
  std::vector<double> times;
  std::vector<TimedPose3> rig;
  const BoardDetector detector(grid, BoardDetectorOptions{});
  const double looks[][4] = {{1.2, 0.0, 0.0, 0.0},   {1.3, 0.5, 0.0, 0.3},  {1.3, -0.5, 0.1, -0.2},
                             {1.25, 0.0, 0.5, 1.0},  {1.3, 0.1, -0.5, 2.0}, {1.4, 0.3, 0.3, -1.0},
                             {1.1, -0.2, -0.3, 0.5}, {1.4, 0.6, -0.2, 2.5}};
  // world_from_grid fixed; each view's camera pose chosen, the rig's follows.
  const Eigen::Isometry3d world_from_grid = testing::RigPose(1.3, -0.4, 0.03, 0.0, 0.0, 0.2);
  double t = 100.0;
  for (const auto& l : looks) {
    const Eigen::Isometry3d camera_from_grid = testing::LookAtGrid(grid, l[0], l[1], l[2], l[3]);
    const Eigen::Isometry3d world_from_base =
        world_from_grid * camera_from_grid.inverse() * base_from_camera.inverse();
    for (double dt : {-0.02, 0.0, 0.02}) rig.push_back({t + dt, world_from_base});
    testing::GridRenderOptions render;
    render.seed = static_cast<unsigned>(t);
    const tagdb::GrayImage image = testing::RenderGrid(grid, camera, camera_from_grid, render);
    BoardView view = ToBoardView(detector.Detect(image), grid);
    view.file = "view" + std::to_string(static_cast<int>(t));
    view.width = image.width;
    view.height = image.height;
    views.push_back(view);
    times.push_back(t);
    t += 1.0;
  }
  const HandEyeSummary s = CalibrateHandEye(views, times, camera, rig, {}, HandEyeOptions{});
  ASSERT_EQ(s.status, HandEyeStatus::kSolved) << s.message;
  const double dt = (s.base_from_camera.translation() - base_from_camera.translation()).norm();
  const double dr = DegFromRad(
      Eigen::AngleAxisd(s.base_from_camera.linear().transpose() * base_from_camera.linear()).angle());
  std::printf(
      "rendered rig: mounting off by %.2f mm, %.4f deg; rms %.3f px; pairs median %.4f deg; sigma t %.2f "
      "mm\n",
      1e3 * dt, dr, s.rms_px, s.median_rotation_error_deg, 1e3 * s.translation_sigma_m.norm());
  EXPECT_EQ(s.views_used, 8);
  EXPECT_LT(dt, kSyntheticTranslationM);
  EXPECT_LT(dr, kSyntheticRotationDeg);
  EXPECT_LT(s.median_rotation_error_deg, kSyntheticPairDeg);
  EXPECT_GT(s.translation_sigma_m.norm(), 0.0);
  // A view outside the rig's time span is left out and named.
  times[3] = 500.0;
  const HandEyeSummary gap = CalibrateHandEye(views, times, camera, rig, {}, HandEyeOptions{});
  EXPECT_EQ(gap.views_used, 7);
  EXPECT_FALSE(gap.views[3].used);
  EXPECT_EQ(gap.views[3].why, "no rig pose at its time");
}

// The D435i frames against the Vicon (../shared/data/aprilgrid-mocap).
TEST(HandEye, RealRigAgainstMotionCapture) {
  const std::string shared = testing::SharedDataDir();
  const std::string dir = shared + "/aprilgrid-mocap";
  if (shared.empty() || !std::filesystem::exists(dir + "/body0/data.csv")) {
    GTEST_SKIP() << "../shared/data/aprilgrid-mocap is absent; hand-eye check skipped";
  }
  const AprilGrid grid = ReadAprilGrid(dir + "/aprilgrid.yaml");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/cam0/data"))
    files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  std::vector<double> times;
  for (const std::string& f : files)
    times.push_back(std::stod(std::filesystem::path(f).stem().string()) * 1e-9);
  const std::vector<BoardView> views = DetectBoardViews(files, grid, BoardDetectionOptions{});
  const CameraCalibrationSummary intrinsics = CalibrateCamera(views, CameraCalibrationOptions{});
  ASSERT_EQ(intrinsics.status, CalibrationStatus::kConverged);
  HandEyeOptions options;
  options.refine_intrinsics = true;
  const HandEyeSummary s =
      CalibrateHandEye(views, times, intrinsics.camera, ReadPoseTrack(dir + "/body0/data.csv"),
                       ReadPoseTrack(dir + "/target0/data.csv"), options);
  ASSERT_EQ(s.status, HandEyeStatus::kSolved) << s.message;
  const Eigen::Vector3d t = s.base_from_camera.translation();
  std::printf(
      "D435i on the Vicon rig: t [%.4f %.4f %.4f] m, rms %.3f px, pairs: rotation median %.3f deg, angle "
      "%.3f deg, "
      "translation %.1f mm\n",
      t.x(), t.y(), t.z(), s.rms_px, s.median_rotation_error_deg, s.median_angle_error_deg,
      1e3 * s.median_translation_error_m);
  EXPECT_EQ(s.views_used, 30);
  EXPECT_LT(s.rms_px, kRealRmsPx);
  EXPECT_LT(s.median_rotation_error_deg, kRealPairRotationDeg);
  EXPECT_LT(s.median_angle_error_deg, kRealAngleDeg);
}

}  // namespace
}  // namespace twintag::calib
