#include "twintag/sim/scene.h"

#include <cmath>

#include "twintag/tagdb/tag_family.h"

namespace twintag::sim {

namespace {

std::vector<Eigen::Vector2d> BoxCorners(const Box& box) {
  const Pose2 map_from_box(box.center.x(), box.center.y(), box.yaw_rad);
  const double hx = 0.5 * box.size.x(), hy = 0.5 * box.size.y();
  return {map_from_box * Eigen::Vector2d(hx, hy), map_from_box * Eigen::Vector2d(-hx, hy),
          map_from_box * Eigen::Vector2d(-hx, -hy), map_from_box * Eigen::Vector2d(hx, -hy)};
}

void AddClosed(const std::vector<Eigen::Vector2d>& points, std::vector<Segment2>* out) {
  for (size_t i = 0; i < points.size(); ++i) out->push_back({points[i], points[(i + 1) % points.size()]});
}

uint32_t Hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// Vertical quad standing on segment a-b, seen from both sides.
Surface WallQuad(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double height, double shade,
                 Pattern pattern, uint32_t seed) {
  Surface s;
  const Eigen::Vector2d d = b - a;
  s.origin = Eigen::Vector3d(a.x(), a.y(), 0.0);
  s.extent_u = d.norm();
  s.axis_u = Eigen::Vector3d(d.x(), d.y(), 0.0) / std::max(1e-12, s.extent_u);
  s.axis_v = Eigen::Vector3d::UnitZ();
  s.extent_v = height;
  s.shade = shade;
  s.pattern = pattern;
  s.texture_seed = seed;
  // Light from above and one side: faces differ a little, as in a hall.
  const Eigen::Vector3d n = s.normal();
  s.light = 0.85 + 0.1 * std::abs(n.x());
  return s;
}

Surface TopFace(const std::vector<Eigen::Vector2d>& outline, double height, double shade, uint32_t seed) {
  Surface s;
  Eigen::Vector2d lo = outline[0], hi = outline[0];
  for (const auto& p : outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  s.origin = Eigen::Vector3d(lo.x(), lo.y(), height);
  s.axis_u = Eigen::Vector3d::UnitX();
  s.axis_v = Eigen::Vector3d::UnitY();
  s.extent_u = hi.x() - lo.x();
  s.extent_v = hi.y() - lo.y();
  for (const auto& p : outline) s.polygon_uv.push_back(p - lo);
  s.shade = shade;
  s.light = 1.05;
  s.texture_seed = seed;
  return s;
}

}  // namespace

bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool Surface::Contains(double u, double v) const {
  if (!bounded()) return true;
  if (!(u >= 0.0 && v >= 0.0 && u <= extent_u && v <= extent_v)) return false;
  return polygon_uv.empty() || PointInPolygon(polygon_uv, u, v);
}

double SceneTag::Sample(double x, double y) const {
  const double half_bitmap = 0.5 * total_width * cell_m;
  const double col_f = (x + half_bitmap) / cell_m;
  const double row_f = (half_bitmap - y) / cell_m;
  if (col_f < 0.0 || row_f < 0.0 || col_f >= total_width || row_f >= total_width) return 1.0;  // Margin.
  const int col = static_cast<int>(col_f), row = static_cast<int>(row_f);
  return bitmap[static_cast<size_t>(row) * total_width + col] / 255.0;
}

std::vector<Segment2> ObstacleSegments(const World& world, double min_height_m) {
  std::vector<Segment2> out;
  for (const Wall& wall : world.walls) {
    if (wall.height_m <= min_height_m) continue;
    for (size_t i = 0; i + 1 < wall.points.size(); ++i) out.push_back({wall.points[i], wall.points[i + 1]});
    if (wall.closed && wall.points.size() > 2) out.push_back({wall.points.back(), wall.points.front()});
  }
  for (const auto& outline : ObstacleFootprints(world, min_height_m)) AddClosed(outline, &out);
  return out;
}

std::vector<std::vector<Eigen::Vector2d>> ObstacleFootprints(const World& world, double min_height_m) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const Box& box : world.boxes) {
    if (box.height_m > min_height_m) out.push_back(BoxCorners(box));
  }
  for (const Polygon& polygon : world.polygons) {
    if (polygon.height_m > min_height_m) out.push_back(polygon.points);
  }
  return out;
}

Scene Scene::Build(const World& world) {
  Scene scene;
  uint32_t seed = 1;
  Surface floor;
  floor.pattern = Pattern::kFloor;
  floor.shade = world.floor_shade;
  floor.light = 1.0;
  floor.texture_seed = Hash(seed++);
  scene.surfaces.push_back(floor);
  if (world.ceiling_height_m > 0.0) {
    Surface ceiling;
    ceiling.origin = Eigen::Vector3d(0.0, 0.0, world.ceiling_height_m);
    ceiling.axis_u = Eigen::Vector3d::UnitY();  // Normal points down.
    ceiling.axis_v = Eigen::Vector3d::UnitX();
    ceiling.shade = 0.75;
    ceiling.light = 0.7;
    ceiling.pattern = Pattern::kPanels;
    ceiling.texture_seed = Hash(seed++);
    scene.surfaces.push_back(ceiling);
  }
  for (const Wall& wall : world.walls) {
    std::vector<Eigen::Vector2d> points = wall.points;
    if (wall.closed && points.size() > 2) points.push_back(points.front());
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      scene.surfaces.push_back(
          WallQuad(points[i], points[i + 1], wall.height_m, wall.shade, Pattern::kPanels, Hash(seed++)));
    }
  }
  auto add_solid = [&](const std::vector<Eigen::Vector2d>& outline, double height, double shade) {
    const uint32_t s = Hash(seed++);
    for (size_t i = 0; i < outline.size(); ++i) {
      scene.surfaces.push_back(
          WallQuad(outline[i], outline[(i + 1) % outline.size()], height, shade, Pattern::kNoise, s + i));
    }
    scene.surfaces.push_back(TopFace(outline, height, std::min(1.0, shade * 1.1), s + 97));
  };
  for (const Box& box : world.boxes) add_solid(BoxCorners(box), box.height_m, box.shade);
  for (const Polygon& polygon : world.polygons) add_solid(polygon.points, polygon.height_m, polygon.shade);

  const auto family = tagdb::TagFamily::Create(world.tags.family);
  for (const Box& box : world.boxes) {
    for (const TagGroup& group : box.tags) {
      for (size_t i = 0; i < group.ids.size(); ++i) {
        SceneTag tag;
        tag.id = group.ids[i];
        tag.size_m = group.size_m;
        tag.map_from_tag = MapFromTag(box, group, i);
        tag.total_width = family->total_width();
        tag.cell_m = group.size_m / family->width_at_border();
        tag.margin_m = world.tag_margin_m;
        tag.bitmap = family->Bitmap(tag.id);
        scene.tags.push_back(std::move(tag));
        if (i > 0) scene.pairs.push_back({group.ids[i - 1], group.ids[i]});
      }
    }
  }
  return scene;
}

}  // namespace twintag::sim
