#include "tag_pair_views.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "twintag/common/angles.h"
#include "twintag/sim/camera_renderer.h"
#include "twintag/sim/scene.h"

namespace twintag::bench {
namespace {

constexpr int kFirstId = 0;
constexpr double kPanelDepthM = 0.2;
constexpr double kFrameMarginRad = 0.05;  // Keeps the pair clear of the image border.

// A panel at the origin facing +x with the pair on it, in a room large
// enough for a 9 m view at 55 degrees.
sim::World PairWorld(const TagPairViewOptions& options) {
  sim::World world;
  world.name = "tag-model";
  world.tags.size_m = options.tag_size_m;
  sim::Box panel;
  panel.name = "panel";
  panel.size = {kPanelDepthM, 8.0};
  panel.height_m = 2.5;
  sim::TagGroup group;
  group.face = sim::BoxFace::kFront;
  group.ids = {kFirstId, kFirstId + 1};
  group.offsets_m = {-0.5 * options.pair_spacing_m, 0.5 * options.pair_spacing_m};
  group.height_m = options.tag_height_m;
  group.size_m = options.tag_size_m;
  panel.tags.push_back(group);
  world.boxes.push_back(panel);
  world.walls.push_back({{{-3.0, -14.0}, {14.0, -14.0}, {14.0, 14.0}, {-3.0, 14.0}}, true, 3.0, 0.65});
  return world;
}

// The robot pose that puts the camera `distance` from the pair's midpoint at
// `view_angle` off the panel's normal, looking at it give or take `yaw_jitter`.
Pose2 BasePose(const Eigen::Vector2d& midpoint, double distance, double view_angle, double yaw_jitter,
               const Eigen::Isometry3d& base_from_camera) {
  const Eigen::Vector2d camera =
      midpoint + distance * Eigen::Vector2d(std::cos(view_angle), std::sin(view_angle));
  const double yaw = NormalizeAngle(view_angle + kPi + yaw_jitter);
  const Eigen::Vector2d camera_in_base = base_from_camera.translation().head<2>();
  const Eigen::Vector2d base = camera - Pose2(0, 0, yaw).rotation() * camera_in_base;
  return Pose2(base.x(), base.y(), yaw);
}

}  // namespace

std::string TagPairViewOptions::Check() const {
  if (distances_m.empty() || view_angles_deg.empty()) return "distances and view angles must not be empty";
  for (double d : distances_m)
    if (!(d > 0.3)) return "distances must be > 0.3 m";
  for (double a : view_angles_deg)
    if (!(std::abs(a) < 80.0)) return "view angles must be within +-80 deg";
  if (views_per_cell < 1) return "views_per_cell must be >= 1";
  if (!(tag_size_m > 0.0) || !(pair_spacing_m > tag_size_m))
    return "need tag_size_m > 0, pair_spacing_m > size";
  return "";
}

TagPairViews RenderTagPairViews(const TagPairViewOptions& options) {
  if (const std::string error = options.Check(); !error.empty()) throw std::invalid_argument(error);
  const sim::World world = PairWorld(options);
  const sim::Scene scene = sim::Scene::Build(world);
  const sim::CameraSim camera;  // The C920 as every bundled world has it.
  const sim::CameraRenderer renderer(scene, camera);
  const tagdb::TagDetector detector(tagdb::DetectorOptions{}, camera.model);

  TagPairViews out;
  out.camera = camera.model;
  out.base_from_camera = camera.base_from_camera;
  const sim::Box& panel = world.boxes.front();
  for (size_t i = 0; i < panel.tags.front().ids.size(); ++i) {
    tagdb::TagRecord record;
    record.id = panel.tags.front().ids[i];
    record.size_m = options.tag_size_m;
    record.map_from_tag = sim::MapFromTag(panel, panel.tags.front(), i);
    out.database.tags.push_back(record);
  }
  out.database.pairs = {{kFirstId, kFirstId + 1}};
  const Eigen::Vector2d midpoint = 0.5 * (out.database.tags[0].map_from_tag.translation().head<2>() +
                                          out.database.tags[1].map_from_tag.translation().head<2>());
  const double half_fov = std::atan(0.5 * camera.model.width / camera.model.fx);

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double distance : options.distances_m) {
    // Both tags (and their white margins) stay in view at any jitter drawn.
    const double pair_half_angle = std::atan((0.5 * options.pair_spacing_m + options.tag_size_m) / distance);
    const double max_jitter = std::max(0.0, half_fov - pair_half_angle - kFrameMarginRad);
    for (double angle_deg : options.view_angles_deg) {
      for (int view = 0; view < options.views_per_cell; ++view) {
        const double side = view % 2 ? -1.0 : 1.0;  // Both sides of the normal.
        TagPairView v;
        v.distance_m = distance;
        v.view_angle_deg = angle_deg;
        v.map_from_base = BasePose(midpoint, distance, side * RadFromDeg(angle_deg), max_jitter * unit(rng),
                                   camera.base_from_camera);
        const Eigen::Isometry3d map_from_camera = v.map_from_base.ToIsometry3() * camera.base_from_camera;
        v.yaw_rate_radps = options.max_yaw_rate_radps * unit(rng);
        const sim::ImageEffects effects = renderer.DrawEffects(v.yaw_rate_radps, rng);
        const sim::GrayImage image = renderer.Render(map_from_camera, effects, rng);
        for (const tagdb::TagDetection& d :
             detector.Detect(image.pixels.data(), image.width, image.height, image.width)) {
          if (out.database.Find(d.id)) v.detections.push_back(d);
        }
        out.views.push_back(std::move(v));
      }
    }
  }
  return out;
}

std::map<double, DualFixConsistency> ScoreDualFixes(const TagPairViews& views,
                                                    const localization::TagMeasurementModel& model,
                                                    double default_size_m) {
  std::map<double, DualFixConsistency> out;
  for (const TagPairView& v : views.views) {
    const auto observations =
        localization::MeasureTags(v.detections, views.camera, views.base_from_camera, views.database,
                                  default_size_m, model, v.yaw_rate_radps);
    if (observations.size() != 2) continue;
    const localization::TagFix fix = localization::BestTagFix(observations, views.database, {});
    if (!fix.ok()) continue;
    const Eigen::Vector3d e(fix.map_from_base.x - v.map_from_base.x, fix.map_from_base.y - v.map_from_base.y,
                            NormalizeAngle(fix.map_from_base.yaw - v.map_from_base.yaw));
    DualFixConsistency& c = out[v.distance_m];
    c.fixes += 1;
    c.nees_sum += e.dot(fix.covariance.inverse() * e);
    c.position_sq_sum_m2 += e.head<2>().squaredNorm();
  }
  return out;
}

}  // namespace twintag::bench
