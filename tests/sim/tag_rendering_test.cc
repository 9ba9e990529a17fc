// Rendered tags must be what a real C920 would give the AprilTag library:
// detected at 1-5 m, with corners close to the true projection.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "sim/sim_test_world.h"
#include "twintag/sim/camera_renderer.h"
#include "twintag/sim/scene.h"
#include "twintag/tagdb/detector.h"

namespace twintag::sim {
namespace {

constexpr double kMaxCornerErrorPx = 0.5;  // The bound at <= 3 m.
// Our refinement's target (issue 4) on the tags it refines; tags whose white
// is clipped (the renderer's exposure jitter, about 1 image in 8) keep the
// library's corners.
constexpr double kMaxRefinedRmsPx = 0.05;
constexpr int kMaxDistance = 11;
// A 16 cm tag36h11 on a 1280 x 720 C920 is 1.8 px per cell at 10 m: real
// detectors find it reliably to about 8 m and rarely past 10 m. The renderer
// must be neither harder nor easier than that.
constexpr int kReliableUpToM = 8;
constexpr double kReliableRate = 0.9;
constexpr double kMaxRateAt11M = 0.5;

struct DistanceStats {
  int rendered = 0;
  int detected = 0;
  double sum_sq = 0.0;
  double max_error = 0.0;
  int corners = 0;
  int refined = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
};

TEST(TagRendering, DetectedAtTheRangesOfARealC920WithAccurateCorners) {
  const World world = testing::TagPanelWorld({0, 1}, {-0.3, 0.3}, /*tag_height_m=*/0.6);
  const Scene scene = Scene::Build(world);
  CameraSim camera;  // C920 defaults.
  const CameraRenderer renderer(scene, camera);
  tagdb::DetectorOptions library_only;
  library_only.refine_corners = false;
  const tagdb::TagDetector library_detector(library_only);
  const tagdb::TagDetector detector(tagdb::DetectorOptions{}, camera.model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> yaw_jitter(-0.25, 0.25), lateral(-0.4, 0.4);

  for (int distance = 1; distance <= kMaxDistance; ++distance) {
    DistanceStats stats, library, refined;
    for (int view = 0; view < 8; ++view) {
      // Robot facing the panel (-x) from `distance` m, camera 0.45 m high.
      const Pose2 map_from_base(0.1 + distance + 0.15, lateral(rng), M_PI + yaw_jitter(rng));
      const Eigen::Isometry3d map_from_camera = map_from_base.ToIsometry3() * camera.base_from_camera;
      ImageEffects effects = renderer.DrawEffects(/*yaw_rate_radps=*/0.0, rng);
      std::vector<TagProjection> truth;
      const GrayImage image = renderer.Render(map_from_camera, effects, rng, &truth);
      const auto detections = detector.Detect(image.pixels.data(), image.width, image.height, image.width);
      const auto library_detections =
          library_detector.Detect(image.pixels.data(), image.width, image.height, image.width);
      for (const TagProjection& p : truth) {
        if (!p.visible) continue;
        ++stats.rendered;
        for (const auto& d : detections) {
          if (d.id != p.id) continue;
          ++stats.detected;
          if (d.corners_refined()) ++stats.refined;
          for (int k = 0; k < 4; ++k) {
            const Eigen::Vector2d error = d.corners_px[k] - p.corners_px[k];
            stats.sum += error;
            stats.sum_sq += error.squaredNorm();
            stats.max_error = std::max(stats.max_error, error.norm());
            ++stats.corners;
            if (d.corners_refined()) {
              refined.sum_sq += error.squaredNorm();
              ++refined.corners;
            }
          }
        }
        for (const auto& d : library_detections) {
          if (d.id != p.id) continue;
          for (int k = 0; k < 4; ++k) {
            library.sum_sq += (d.corners_px[k] - p.corners_px[k]).squaredNorm();
            ++library.corners;
          }
        }
      }
    }
    const double rms = std::sqrt(stats.sum_sq / std::max(1, stats.corners));
    const double library_rms = std::sqrt(library.sum_sq / std::max(1, library.corners));
    const double refined_rms = std::sqrt(refined.sum_sq / std::max(1, refined.corners));
    std::printf(
        "distance %d m: detected %d/%d (%d refined), corner RMS %.3f px (refined only %.3f, library alone "
        "%.3f), "
        "max %.3f px, mean (%.3f, %.3f) px\n",
        distance, stats.detected, stats.rendered, stats.refined, rms, refined_rms, library_rms,
        stats.max_error, stats.sum.x() / std::max(1, stats.corners),
        stats.sum.y() / std::max(1, stats.corners));
    ASSERT_GT(stats.rendered, 0);
    const double rate = static_cast<double>(stats.detected) / stats.rendered;
    if (distance <= 5) {
      EXPECT_EQ(stats.detected, stats.rendered) << "at " << distance << " m";
    }
    if (distance <= kReliableUpToM) {
      EXPECT_GE(rate, kReliableRate) << "at " << distance << " m";
    }
    if (distance == 11) {
      EXPECT_LE(rate, kMaxRateAt11M);
    }
    if (distance <= 3) {
      EXPECT_LT(stats.max_error, kMaxCornerErrorPx) << "at " << distance << " m";
      EXPECT_LT(refined_rms, kMaxRefinedRmsPx) << "at " << distance << " m";
      EXPECT_GE(stats.refined, stats.detected * 3 / 4) << "at " << distance << " m";
      EXPECT_LT(rms, library_rms) << "at " << distance << " m";
    }
  }
}

}  // namespace
}  // namespace twintag::sim
