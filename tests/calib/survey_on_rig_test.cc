// `twintag survey` on a camera-only recording whose rig poses are known
// (motion capture, a rendered rig), scored by `twintag eval tags` against the
// board's own layout: the commissioning engineer's check of a camera's
// intrinsics and mounting before a factory survey.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calib/grid_rendering.h"
#include "testing/temp_dir.h"
#include "twintag/calib/hand_eye.h"
#include "twintag/calib/mounting_file.h"
#include "twintag/common/camera_model.h"

namespace twintag::calib {
namespace {

// Named tolerances near what the tests print.
constexpr double kRenderedCentreRmsM = 0.0001;    // Measured 0.04 mm (board detector), 0.06 (library).
constexpr double kRenderedNormalDeg = 0.1;        // Any tag's; measured 0.074 / 0.068 deg.
constexpr double kRenderedBoardNormalDeg = 0.03;  // Measured 0.003 / 0.019 deg.
constexpr int kRenderedLibraryTags = 12;          // Measured 14 of 36 (the board detector: 36).
constexpr double kRealCentreRmsM = 0.0007;        // Measured 0.64 mm (target 1 mm).
constexpr double kRealBoardNormalDeg = 0.18;      // Measured 0.157 deg (target 0.2).
constexpr double kRealScaleOff = 0.001;           // Measured 1.00046.

const char* kGridYaml = "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n";

void WriteAslPose(std::ofstream& out, long long ns, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  char line[256];
  std::snprintf(line, sizeof(line), "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ns, t.x(), t.y(), t.z(),
                q.x(), q.y(), q.z(), q.w());
  out << line;
}

nlohmann::json EvalTags(const std::string& tags, const std::string& grid, const std::string& json) {
  const auto r = testing::RunCommand(testing::TwintagBinary() + " eval tags " + tags + " --board " + grid +
                                     " --json " + json);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::printf("%s", r.output.c_str());
  return nlohmann::json::parse(testing::ReadText(json));
}

// A rig moving in 3D (no robot's plane) around a still board: the survey
// must place every tag where the layout has it.
TEST(SurveyOnARig, RenderedRigPutsEveryTagOnTheLayout) {
  testing::TempDir dir;
  testing::WriteText(dir / "grid.yaml", kGridYaml);
  const AprilGrid grid;
  const CameraModel camera = testing::TestCamera();
  WriteCameraYaml(dir / "camera.yaml", camera);
  HandEyeSummary mounting;
  mounting.base_from_camera = testing::RigPose(0.10, 0.02, -0.09, 0.3, -1.2, 2.0);
  WriteMountingFile(dir / "extrinsics.yaml", mounting);
  const Eigen::Isometry3d world_from_grid = testing::RigPose(1.3, -0.4, 0.03, 0.0, 0.0, 0.2);
  const double looks[][4] = {{1.2, 0.0, 0.0, 0.0},   {1.3, 0.5, 0.0, 0.3},  {1.3, -0.5, 0.1, -0.2},
                             {1.25, 0.0, 0.5, 1.0},  {1.3, 0.1, -0.5, 2.0}, {1.4, 0.3, 0.3, -1.0},
                             {1.1, -0.2, -0.3, 0.5}, {1.4, 0.6, -0.2, 2.5}};
  std::filesystem::create_directories(dir / "cam0");
  std::ofstream rig(dir / "rig.csv");
  rig << "#timestamp [ns],x,y,z,qx,qy,qz,qw\n";
  std::string images;
  long long ns = 1000000000000LL;
  for (const auto& l : looks) {
    const Eigen::Isometry3d camera_from_grid = testing::LookAtGrid(grid, l[0], l[1], l[2], l[3]);
    const Eigen::Isometry3d world_from_base =
        world_from_grid * camera_from_grid.inverse() * mounting.base_from_camera.inverse();
    for (long long dt : {-20000000LL, 0LL, 20000000LL}) WriteAslPose(rig, ns + dt, world_from_base);
    testing::GridRenderOptions render;
    render.seed = static_cast<unsigned>(ns % 1000003);
    render.blur_sigma_px = 0.3;
    const tagdb::GrayImage image = testing::RenderGrid(grid, camera, camera_from_grid, render);
    const std::string path = dir / ("cam0/" + std::to_string(ns) + ".png");
    cv::imwrite(path, cv::Mat(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data())));
    images += " " + path;
    ns += 1000000000LL;
  }
  rig.close();
  const std::string survey = testing::TwintagBinary() + " survey --images" + images + " --camera " +
                             (dir / "camera.yaml") + " --extrinsics " + (dir / "extrinsics.yaml") +
                             " --trajectory " + (dir / "rig.csv") + " --quiet";
  // The board's own detector finds every tag.
  auto r = testing::RunCommand(survey + " --board " + (dir / "grid.yaml") + " --out " + (dir / "board.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = EvalTags(dir / "board.yaml", dir / "grid.yaml", dir / "score.json");
  EXPECT_EQ(j["matched"], 36);
  EXPECT_LT(j["centre_rms_m"].get<double>(), kRenderedCentreRmsM);
  EXPECT_LT(j["normal_max_deg"].get<double>(), kRenderedNormalDeg);
  EXPECT_LT(j["board_normal_deg"].get<double>(), kRenderedBoardNormalDeg);
  // The factory detector on the grid's family: the tags it decodes (the
  // grid's corner squares merge with many) land as well.
  r = testing::RunCommand(survey + " --tag-family tag36h11b2 --tag-size 0.088 --out " + (dir / "tags.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = EvalTags(dir / "tags.yaml", dir / "grid.yaml", dir / "score.json");
  EXPECT_GE(j["matched"].get<int>(), kRenderedLibraryTags);
  EXPECT_LT(j["centre_rms_m"].get<double>(), kRenderedCentreRmsM);
  EXPECT_LT(j["normal_max_deg"].get<double>(), kRenderedNormalDeg);
  EXPECT_LT(j["board_normal_deg"].get<double>(), kRenderedBoardNormalDeg);
}

// The real D435i frames on the Vicon rig (../shared/data/aprilgrid-mocap):
// the camera calibrated on the board, mounted by the hand-eye with the
// intrinsics refined, then the grid surveyed with the rig's poses.
TEST(SurveyOnARig, RealAprilgridAgainstTheGridLayout) {
  const std::string shared = testing::SharedDataDir();
  const std::string data = shared + "/aprilgrid-mocap";
  if (shared.empty() || !std::filesystem::exists(data + "/body0/data.csv")) {
    GTEST_SKIP() << "../shared/data/aprilgrid-mocap is absent; the survey on the Vicon rig is skipped";
  }
  testing::TempDir dir;
  std::string images;
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(data + "/cam0/data"))
    files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) images += " " + f;
  const std::string twintag = testing::TwintagBinary();
  const std::string board = data + "/aprilgrid.yaml";
  auto r = testing::RunCommand(twintag + " calibrate camera" + images + " --board " + board + " --out " +
                               (dir / "board-camera.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::RunCommand(twintag + " calibrate extrinsics" + images + " --board " + board + " --camera " +
                          (dir / "board-camera.yaml") + " --trajectory " + data + "/body0/data.csv" +
                          " --target-trajectory " + data +
                          "/target0/data.csv --refine-intrinsics --camera-out " + (dir / "camera.yaml") +
                          " --out " + (dir / "extrinsics.yaml") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::RunCommand(twintag + " survey --images" + images + " --camera " + (dir / "camera.yaml") +
                          " --extrinsics " + (dir / "extrinsics.yaml") + " --board " + board +
                          " --trajectory " + data + "/body0/data.csv --out " + (dir / "tags.yaml") +
                          " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = EvalTags(dir / "tags.yaml", board, dir / "score.json");
  EXPECT_EQ(j["matched"], 36);
  EXPECT_LT(j["centre_rms_m"].get<double>(), kRealCentreRmsM);
  EXPECT_LT(j["board_normal_deg"].get<double>(), kRealBoardNormalDeg);
  EXPECT_LT(std::abs(j["scale"].get<double>() - 1.0), kRealScaleOff);
}

TEST(SurveyOnARig, BadInputIsNamed) {
  testing::TempDir dir;
  const std::string twintag = testing::TwintagBinary();
  testing::WriteText(dir / "1000000000000.png", "not an image");
  const std::string image = dir / "1000000000000.png";
  WriteCameraYaml(dir / "camera.yaml", testing::TestCamera());
  HandEyeSummary mounting;
  WriteMountingFile(dir / "extrinsics.yaml", mounting);
  testing::WriteText(dir / "rig.csv",
                     "#timestamp [ns],x,y,z,qx,qy,qz,qw\n999000000000,0,0,0,0,0,0,1\n"
                     "1001000000000,0,0,0,0,0,0,1\n");
  const std::string base = twintag + " survey --out " + (dir / "tags.yaml") + " --quiet";
  const std::string full = " --images " + image + " --camera " + (dir / "camera.yaml") + " --extrinsics " +
                           (dir / "extrinsics.yaml") + " --tag-size 0.088";
  struct Case {
    std::string args, expect;
  } cases[] = {
      {full, "--map"},  // No trajectory.
      {full + " --trajectory " + (dir / "rig.csv") + " --map " + dir.path(), "exactly one of --map"},
      {" --images " + image + " --trajectory " + (dir / "rig.csv"), "needs --camera"},
      {full + " --trajectory " + (dir / "rig.csv") + " --tag-family tag99h1", "unknown tag family 'tag99h1'"},
      {full + " --trajectory " + (dir / "rig.csv") + " --tag-size -1", "--tag-size"},
      {" " + dir.path() + full + " --trajectory " + (dir / "rig.csv"), "not both"},
      {full + " --trajectory " + (dir / "missing.csv"), "missing.csv"},
  };
  for (const Case& c : cases) {
    const auto r = testing::RunCommand(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
  // A mounting file with a misspelt key.
  testing::WriteText(dir / "bad.yaml", "base_from_camera: [0, 0, 0, 0, 0, 0, 1]\nrms: 1\n");
  auto r = testing::RunCommand(base + " --images " + image + " --camera " + (dir / "camera.yaml") +
                               " --extrinsics " + (dir / "bad.yaml") + " --tag-size 0.088 --trajectory " +
                               (dir / "rig.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rms"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "tags.yaml"));
  // An image of another size than the camera's.
  cv::imwrite(dir / "1000500000000.png", cv::Mat(80, 100, CV_8UC1, cv::Scalar(128)));
  r = testing::RunCommand(base + " --images " + (dir / "1000500000000.png") + " --camera " +
                          (dir / "camera.yaml") + " --extrinsics " + (dir / "extrinsics.yaml") +
                          " --tag-size 0.088 --trajectory " + (dir / "rig.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("1000500000000.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("image is 100 x 80, the camera 640 x 480"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "tags.yaml"));
  // eval tags: no layout, too few tags in common.
  testing::WriteText(dir / "grid.yaml", kGridYaml);
  testing::WriteText(dir / "one.yaml",
                     "format: twintag-tagdb\nversion: 1\nframe: map\nfamily: tag36h11b2\ntags:\n"
                     "  - {id: 0, size: 0.088, position: [0, 0, 0], orientation: [0, 0, 0, 1]}\n");
  r = testing::RunCommand(twintag + " eval tags " + (dir / "one.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--board"), std::string::npos) << r.output;
  r = testing::RunCommand(twintag + " eval tags " + (dir / "one.yaml") + " --board " + (dir / "grid.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("at least 3"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace twintag::calib
