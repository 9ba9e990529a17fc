#pragma once
// Geometry derived from a World once: the 2D segments the LiDAR sees, the
// textured planar surfaces and tag plates the camera sees.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "twintag/sim/world.h"

namespace twintag::sim {

struct Segment2 {
  Eigen::Vector2d a, b;
};

// Edges of every wall, box and polygon whose top is above `min_height_m`
// (obstacles lower than the scan plane are invisible to the LiDAR).
std::vector<Segment2> ObstacleSegments(const World& world, double min_height_m);
// Closed outlines of solid obstacles (boxes, polygons) above `min_height_m`.
std::vector<std::vector<Eigen::Vector2d>> ObstacleFootprints(const World& world, double min_height_m);

// Even-odd rule; either winding.
bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y);

enum class Pattern { kNoise, kPanels, kFloor };

struct Surface {
  // Points are origin + u * axis_u + v * axis_v for u in [0, extent_u],
  // v in [0, extent_v]; infinite extents make an unbounded plane.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();
  double extent_u = std::numeric_limits<double>::infinity();
  double extent_v = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> polygon_uv;  // If set, the outline in (u, v).
  Pattern pattern = Pattern::kNoise;
  double shade = 0.5;
  double light = 1.0;  // Illumination factor of this orientation.
  uint32_t texture_seed = 0;

  Eigen::Vector3d normal() const { return axis_u.cross(axis_v).normalized(); }
  bool bounded() const { return std::isfinite(extent_u) && std::isfinite(extent_v); }
  bool Contains(double u, double v) const;
};

struct SceneTag {
  int id = 0;
  double size_m = 0.16;
  Eigen::Isometry3d map_from_tag = Eigen::Isometry3d::Identity();
  int total_width = 10;         // Bitmap cells across.
  double cell_m = 0.02;         // Edge of one bitmap cell.
  double margin_m = 0.01;       // White paper beyond the bitmap.
  std::vector<uint8_t> bitmap;  // Row 0 at the top.

  double plate_half_width() const { return 0.5 * total_width * cell_m + margin_m; }
  // Albedo-free value in [0, 1] at a point of the tag plane (x right, y up).
  double Sample(double x, double y) const;
};

struct TruthPair {
  int a = 0, b = 0;
};

struct Scene {
  std::vector<Surface> surfaces;  // Everything but the tags.
  std::vector<SceneTag> tags;
  std::vector<TruthPair> pairs;

  static Scene Build(const World& world);
};

}  // namespace twintag::sim
