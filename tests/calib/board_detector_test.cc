#include "twintag/calib/board_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calib/grid_rendering.h"
#include "twintag/calib/x_junction.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::calib {
namespace {

// Corner error against the renderer's truth, over a view's usable corners
// (a grid tag's corner that could not be placed is marked and not scored).
struct CornerErrors {
  int tags = 0;
  int unusable_corners = 0;
  double rms_px = 0.0, max_px = 0.0;
};

CornerErrors Score(const BoardDetection& found, const AprilGrid& grid, const CameraModel& camera,
                   const Eigen::Isometry3d& camera_from_grid) {
  CornerErrors e;
  double sum_sq = 0.0;
  int corners = 0;
  for (const BoardTag& tag : found.tags) {
    ++e.tags;
    for (int k = 0; k < 4; ++k) {
      if (!tag.corner_valid[k]) {
        ++e.unusable_corners;
        continue;
      }
      ++corners;
      const Eigen::Vector2d truth =
          *camera.Project(camera_from_grid * grid.CornerInGrid(tag.detection.id, k));
      const double r = (tag.detection.corners_px[k] - truth).norm();
      sum_sq += r * r;
      e.max_px = std::max(e.max_px, r);
    }
  }
  e.rms_px = corners > 0 ? std::sqrt(sum_sq / corners) : 0.0;
  return e;
}

TEST(TagFamily, KalibrVariantHasTheWiderBorder) {
  const auto b2 = tagdb::TagFamily::Create("tag36h11b2");
  const auto stock = tagdb::TagFamily::Create("tag36h11");
  EXPECT_EQ(b2->width_at_border(), 10);
  EXPECT_EQ(b2->total_width(), 12);
  EXPECT_EQ(b2->border_cells(), 2);
  EXPECT_EQ(b2->num_codes(), stock->num_codes());
  // Same code, moved one cell inwards inside a black ring two cells wide.
  const std::vector<uint8_t> a = b2->Bitmap(5), b = stock->Bitmap(5);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_EQ(a[(r + 3) * 12 + c + 3], b[(r + 2) * 10 + c + 2]) << r << "," << c;
  }
  for (int i = 1; i < 11; ++i) {
    EXPECT_EQ(a[2 * 12 + i], 0);
    EXPECT_EQ(a[i * 12 + 9], 0);
  }
}

// A frontal and a steep view: every tag found, corners on the truth.
TEST(BoardDetector, FindsEveryTagWithSubPixelCorners) {
  const AprilGrid grid;
  const CameraModel camera = testing::TestCamera();
  const BoardDetector detector(grid, BoardDetectorOptions{});
  for (const auto& [pitch, yaw] : {std::pair{0.1, 0.2}, std::pair{0.75, -0.4}}) {
    const Eigen::Isometry3d camera_from_grid = testing::LookAtGrid(grid, 1.3, 0.15, pitch, yaw);
    const tagdb::GrayImage image = testing::RenderGrid(grid, camera, camera_from_grid, {});
    const BoardDetection found = detector.Detect(image);
    const CornerErrors e = Score(found, grid, camera, camera_from_grid);
    std::printf("view pitch %.2f: %d tags, rms %.3f px, max %.3f px, %d corners unusable\n", pitch, e.tags,
                e.rms_px, e.max_px, e.unusable_corners);
    EXPECT_EQ(e.tags, 36) << "pitch " << pitch;
    EXPECT_LE(e.unusable_corners, 2);
    EXPECT_EQ(found.dropped_library_tags, 0);
    EXPECT_LT(e.rms_px, 0.065) << "pitch " << pitch;  // Measured 0.043 and 0.054.
    EXPECT_LT(e.max_px, 0.2) << "pitch " << pitch;    // Measured 0.18.
  }
}

// A blurred, turned, steep view: the library alone decodes few of the tags
// (they merge with their corner squares), the completion finds them all.
// On these ideal renderings the edge fits are as good as the X-junctions
// (0.039 vs 0.053 px); on real frames, with a clipped white, the
// X-junctions win (RealAprilgridFrames).
TEST(BoardDetector, CompletionFindsWhatTheLibraryMisses) {
  const AprilGrid grid;
  const CameraModel camera = testing::TestCamera();
  const Eigen::Isometry3d camera_from_grid = testing::LookAtGrid(grid, 1.3, 0.3, 0.7, 0.7);
  testing::GridRenderOptions render;
  render.blur_sigma_px = 1.0;
  const tagdb::GrayImage image = testing::RenderGrid(grid, camera, camera_from_grid, render);
  BoardDetectorOptions library_only;
  library_only.completion.enabled = false;
  library_only.x_junctions = false;
  BoardDetectorOptions no_x;
  no_x.x_junctions = false;
  const CornerErrors full = Score(BoardDetector(grid, {}).Detect(image), grid, camera, camera_from_grid);
  const CornerErrors edges = Score(BoardDetector(grid, no_x).Detect(image), grid, camera, camera_from_grid);
  const CornerErrors library =
      Score(BoardDetector(grid, library_only).Detect(image), grid, camera, camera_from_grid);
  std::printf(
      "blurred steep view: library %d tags; completion %d tags, rms %.3f px; + X-junctions %d tags, rms %.3f "
      "px\n",
      library.tags, edges.tags, edges.rms_px, full.tags, full.rms_px);
  EXPECT_LT(library.tags, 30);
  EXPECT_EQ(full.tags, 36);
  EXPECT_EQ(edges.tags, 36);
  EXPECT_LT(full.rms_px, 0.07);
  EXPECT_LT(edges.rms_px, 0.05);
}

// Measured 0.054 px: the 8 x 8 box-integrated rendering is not exactly
// symmetric about a crossing at a sub-pixel offset.
constexpr double kJunctionPx = 0.07;

TEST(XJunction, FindsTheCrossingOfTwoEdges) {
  // A blurred checker crossing at (20.3, 17.8) in a 40 x 40 image.
  tagdb::GrayImage image;
  image.width = image.height = 40;
  image.pixels.resize(1600);
  const Eigen::Vector2d truth(20.3, 17.8);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      double sum = 0.0;
      for (int j = 0; j < 8; ++j) {
        for (int i = 0; i < 8; ++i) {
          const double dx = x - 0.5 + (i + 0.5) / 8 - truth.x(), dy = y - 0.5 + (j + 0.5) / 8 - truth.y();
          // Lines through the truth, tilted 10 and 95 degrees.
          const double a = dx * std::sin(0.17) - dy * std::cos(0.17),
                       b = dx * std::sin(1.66) - dy * std::cos(1.66);
          sum += (a * b > 0.0) ? 220.0 : 30.0;
        }
      }
      image.pixels[y * 40 + x] = static_cast<uint8_t>(std::lround(sum / 64.0));
    }
  }
  for (const XJunctionMethod method : {XJunctionMethod::kSaddle, XJunctionMethod::kGradient}) {
    Eigen::Vector2d at(19.9, 18.2);  // 0.57 px off.
    XJunctionOptions options{4.0};
    options.method = method;
    const XJunctionSummary s = RefineXJunction(image, options, &at);
    ASSERT_EQ(s.status, XJunctionStatus::kRefined);
    std::printf("junction %s: %.3f px off\n", method == XJunctionMethod::kSaddle ? "saddle" : "gradient",
                (at - truth).norm());
    EXPECT_LT((at - truth).norm(), kJunctionPx);
  }
  Eigen::Vector2d flat(5.0, 5.0);  // A uniform area has no junction.
  EXPECT_NE(RefineXJunction(image, XJunctionOptions{3.0}, &flat).status, XJunctionStatus::kRefined);
}

}  // namespace
}  // namespace twintag::calib
