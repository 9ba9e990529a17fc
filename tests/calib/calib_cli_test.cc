// twintag detect / calibrate as a user runs them.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calib/grid_rendering.h"
#include "testing/temp_dir.h"
#include "twintag/common/camera_model.h"

namespace twintag::calib {
namespace {

const char* kGridYaml = "target_type: 'aprilgrid'\ntagCols: 6\ntagRows: 6\ntagSize: 0.088\ntagSpacing: 0.3\n";

std::string WriteRenderedView(const testing::TempDir& dir, const std::string& name) {
  const AprilGrid grid;
  const tagdb::GrayImage image =
      testing::RenderGrid(grid, testing::TestCamera(), testing::LookAtGrid(grid, 1.3, 0.2, 0.3, 0.4), {});
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data()));
  cv::imwrite(dir / name, m);
  return dir / name;
}

TEST(DetectCommand, WritesJsonWithGridCornerIds) {
  testing::TempDir dir;
  testing::WriteText(dir / "grid.yaml", kGridYaml);
  const std::string image = WriteRenderedView(dir, "view.png");
  const auto r =
      testing::RunCommand(testing::TwintagBinary() + " detect " + image + " --board " + (dir / "grid.yaml") +
                          " --json " + (dir / "det.json") + " --draw " + (dir / "draw"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(dir / "det.json"));
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["family"], "tag36h11b2");
  EXPECT_EQ(j["images"][0]["board_tags"], 36);
  const nlohmann::json& tag = j["images"][0]["tags"][0];
  EXPECT_EQ(tag["corners"].size(), 4u);
  EXPECT_EQ(tag["grid_corner_ids"][2], tag["id"].get<int>() * 4 + 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "draw/view.png"));
  // The stock family does not decode these tags.
  const auto stock = testing::RunCommand(testing::TwintagBinary() + " detect " + image + " --quiet");
  EXPECT_NE(stock.output.find("detect: 0 tags"), std::string::npos) << stock.output;
}

TEST(DetectCommand, BadInputNamesWhatIsWrong) {
  testing::TempDir dir;
  testing::WriteText(dir / "not-an-image.png", "hello");
  auto r = testing::RunCommand(testing::TwintagBinary() + " detect " + (dir / "not-an-image.png"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not-an-image.png"), std::string::npos) << r.output;
  const std::string image = WriteRenderedView(dir, "view.png");
  r = testing::RunCommand(testing::TwintagBinary() + " detect " + image + " --family tag99h1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tag36h11b2"), std::string::npos) << r.output;  // The known list.
  EXPECT_FALSE(std::filesystem::exists(dir / "det.json"));
}

TEST(CalibrateCommand, TooFewViewsFailsWithoutWritingTheCamera) {
  testing::TempDir dir;
  testing::WriteText(dir / "grid.yaml", kGridYaml);
  const std::string image = WriteRenderedView(dir, "view.png");
  const auto r = testing::RunCommand(testing::TwintagBinary() + " calibrate camera " + image + " --board " +
                                     (dir / "grid.yaml") + " --out " + (dir / "camera.yaml") + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // Bad input: the images cannot calibrate a camera.
  EXPECT_NE(r.output.find("views"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "camera.yaml"));
  const auto range = testing::RunCommand(testing::TwintagBinary() + " calibrate camera " + image +
                                         " --board " + (dir / "grid.yaml") + " --out " +
                                         (dir / "camera.yaml") + " --min-coverage 2 --quiet");
  EXPECT_EQ(range.exit_code, 2) << range.output;
  EXPECT_NE(range.output.find("min_coverage"), std::string::npos) << range.output;
  testing::WriteText(dir / "checker.yaml", "target_type: checkerboard\n");
  const auto bad = testing::RunCommand(testing::TwintagBinary() + " calibrate camera " + image + " --board " +
                                       (dir / "checker.yaml") + " --out " + (dir / "camera.yaml"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("checker.yaml"), std::string::npos) << bad.output;
}

TEST(CalibrateCommand, ExtrinsicsNeedsTimeStampedImageNames) {
  testing::TempDir dir;
  testing::WriteText(dir / "grid.yaml", kGridYaml);
  WriteCameraYaml(dir / "camera.yaml", testing::TestCamera());
  testing::WriteText(dir / "rig.csv", "timestamp [ns],x,y,z,qx,qy,qz,qw\n1000000000,0,0,0,0,0,0,1\n");
  const std::string image = WriteRenderedView(dir, "view.png");
  const auto r =
      testing::RunCommand(testing::TwintagBinary() + " calibrate extrinsics " + image + " --board " +
                          (dir / "grid.yaml") + " --camera " + (dir / "camera.yaml") + " --trajectory " +
                          (dir / "rig.csv") + " --out " + (dir / "ext.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("view.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nanoseconds"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "ext.yaml"));
  // With an index the names are free, but every image must be listed.
  testing::WriteText(dir / "images.csv", "t,file\n1.0,images/other.png\n");
  const auto unlisted = testing::RunCommand(
      testing::TwintagBinary() + " calibrate extrinsics " + image + " --board " + (dir / "grid.yaml") +
      " --camera " + (dir / "camera.yaml") + " --trajectory " + (dir / "rig.csv") + " --image-times " +
      (dir / "images.csv") + " --out " + (dir / "ext.yaml"));
  EXPECT_EQ(unlisted.exit_code, 2) << unlisted.output;
  EXPECT_NE(unlisted.output.find("view.png"), std::string::npos) << unlisted.output;
  EXPECT_NE(unlisted.output.find("not listed in"), std::string::npos) << unlisted.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "ext.yaml"));
  // A trajectory that does not cover the images: bad input, each view named.
  testing::WriteText(dir / "listed.csv", "t,file\n500.0,view.png\n");
  const auto uncovered = testing::RunCommand(
      testing::TwintagBinary() + " calibrate extrinsics " + image + " --board " + (dir / "grid.yaml") +
      " --camera " + (dir / "camera.yaml") + " --trajectory " + (dir / "rig.csv") + " --image-times " +
      (dir / "listed.csv") + " --out " + (dir / "ext.yaml") + " --quiet");
  EXPECT_EQ(uncovered.exit_code, 2) << uncovered.output;
  EXPECT_NE(uncovered.output.find("rig.csv"), std::string::npos) << uncovered.output;
  EXPECT_NE(uncovered.output.find("view.png: no rig pose at its time"), std::string::npos)
      << uncovered.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "ext.yaml"));
}

}  // namespace
}  // namespace twintag::calib
