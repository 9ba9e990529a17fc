#include "twintag/sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/tagdb/tag_family.h"

namespace twintag::sim {

namespace {

constexpr double kNear = 0.05;          // Nothing closer than 5 cm is drawn.
constexpr double kTagBlack = 0.03;      // Albedo of the printed black.
constexpr double kTagWhite = 0.85;      // Albedo of matte white paper.
constexpr double kNoSurface = 0.25;     // Where a ray hits nothing.
constexpr double kFullScaleDn = 240.0;  // DN of albedo 1 at gain 1.

uint32_t Hash3(int32_t x, int32_t y, uint32_t seed) {
  uint32_t h =
      static_cast<uint32_t>(x) * 0x8da6b343U ^ static_cast<uint32_t>(y) * 0xd8163841U ^ seed * 0xcb1ab31fU;
  h ^= h >> 13;
  h *= 0x5bd1e995U;
  h ^= h >> 15;
  return h;
}

double Lattice(int32_t x, int32_t y, uint32_t seed) { return Hash3(x, y, seed) * (1.0 / 4294967295.0); }

double ValueNoise(double u, double v, uint32_t seed) {
  const double fu = std::floor(u), fv = std::floor(v);
  const auto iu = static_cast<int32_t>(fu), iv = static_cast<int32_t>(fv);
  double su = u - fu, sv = v - fv;
  su = su * su * (3.0 - 2.0 * su);
  sv = sv * sv * (3.0 - 2.0 * sv);
  const double a = Lattice(iu, iv, seed), b = Lattice(iu + 1, iv, seed);
  const double c = Lattice(iu, iv + 1, seed), d = Lattice(iu + 1, iv + 1, seed);
  return (a + (b - a) * su) + ((c + (d - c) * su) - (a + (b - a) * su)) * sv;
}

// Band-limited fractal noise in [0, 1]: octaves finer than the pixel
// footprint fade to their mean, so distant surfaces do not alias.
double Fbm(double u, double v, uint32_t seed, double footprint_m) {
  static constexpr double kWavelengths[] = {1.6, 0.8, 0.4, 0.2, 0.1, 0.05};
  double sum = 0.0, norm = 0.0, amplitude = 1.0;
  for (int k = 0; k < 6; ++k) {
    const double lambda = kWavelengths[k];
    const double weight = std::clamp((lambda / std::max(footprint_m, 1e-6) - 2.0) / 2.0, 0.0, 1.0);
    const double n = weight > 0.0 ? ValueNoise(u / lambda, v / lambda, seed + 131 * k) : 0.5;
    sum += amplitude * (weight * n + (1.0 - weight) * 0.5);
    norm += amplitude;
    amplitude *= 0.6;
  }
  return sum / norm;
}

// Dark seam lines every `period` metres, blended by pixel coverage.
double Seams(double coordinate, double period, double width, double footprint_m) {
  const double phase = coordinate / period - std::floor(coordinate / period);
  const double distance = std::min(phase, 1.0 - phase) * period;
  const double coverage =
      std::clamp((0.5 * width + 0.5 * footprint_m - distance) / std::max(footprint_m, 1e-6), 0.0, 1.0) *
      std::min(1.0, width / std::max(footprint_m, 1e-6));
  return 1.0 - 0.45 * coverage;
}

double Texture(const Surface& s, double u, double v, double footprint_m) {
  const double n = Fbm(u, v, s.texture_seed, footprint_m);
  switch (s.pattern) {
    case Pattern::kNoise:
      return s.shade * (0.7 + 0.6 * n);
    case Pattern::kPanels:
      return s.shade * (0.8 + 0.4 * n) * Seams(u, 1.25, 0.015, footprint_m) *
             Seams(v, 2.0, 0.02, footprint_m);
    case Pattern::kFloor:
      return s.shade * (0.65 + 0.7 * n) * Seams(u, 1.0, 0.01, footprint_m) * Seams(v, 1.0, 0.01, footprint_m);
  }
  return s.shade;
}

double FaceLight(const Eigen::Vector3d& normal_in_map) { return 0.85 + 0.1 * std::abs(normal_in_map.x()); }

// Plane through the camera centre or the near plane: a.x + b.y + c.z + d >= 0.
using ClipPlane = Eigen::Vector4d;

std::vector<Eigen::Vector3d> Clip(const std::vector<Eigen::Vector3d>& polygon, const ClipPlane& plane) {
  std::vector<Eigen::Vector3d> out;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = polygon[i];
    const Eigen::Vector3d& b = polygon[(i + 1) % n];
    const double da = plane.head<3>().dot(a) + plane[3];
    const double db = plane.head<3>().dot(b) + plane[3];
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

}  // namespace

struct CameraRenderer::Buffers {
  // A surface's plane in the camera frame, computed once per image.
  struct SurfaceInCamera {
    Eigen::Vector3d u_axis, v_axis, normal;
    double plane_offset = 0.0;  // normal . origin
    double origin_u = 0.0, origin_v = 0.0;
  };
  int width = 0, height = 0;
  std::vector<SurfaceInCamera> surfaces;
  std::vector<float> depth;      // Optical-axis depth of the nearest surface.
  std::vector<int32_t> surface;  // Index into scene.surfaces, -1 for none.
  std::vector<float> intensity;  // Linear albedo x light.

  Buffers(int w, int h)
      : width(w),
        height(h),
        depth(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity()),
        surface(static_cast<size_t>(w) * h, -1),
        intensity(static_cast<size_t>(w) * h, static_cast<float>(kNoSurface)) {}
};

CameraRenderer::CameraRenderer(const Scene& scene, const CameraSim& camera) : scene_(scene), camera_(camera) {
  const CameraModel& m = camera_.model;
  rays_.resize(static_cast<size_t>(m.width) * m.height);
  double max_x = 0.0, max_y = 0.0;
  for (int y = 0; y < m.height; ++y) {
    for (int x = 0; x < m.width; ++x) {
      const auto ray = m.Unproject(Eigen::Vector2d(x, y));
      // Camera validation guarantees the model inverts inside the image.
      const Eigen::Vector2d r = ray ? ray->head<2>() : Eigen::Vector2d(1e3, 1e3);
      rays_[static_cast<size_t>(y) * m.width + x] = r.cast<float>();
      max_x = std::max(max_x, std::abs(r.x()));
      max_y = std::max(max_y, std::abs(r.y()));
    }
  }
  max_ray_x_ = 1.05 * max_x + 0.01;
  max_ray_y_ = 1.05 * max_y + 0.01;
}

bool CameraRenderer::PixelBounds(const std::vector<Eigen::Vector3d>& polygon_in_camera, int* x0, int* y0,
                                 int* x1, int* y1) const {
  // Clip to a frustum slightly wider than the image, where the distortion
  // model is monotonic, then project sampled edges.
  std::vector<Eigen::Vector3d> clipped = polygon_in_camera;
  const ClipPlane planes[] = {{0, 0, 1, -kNear},
                              {-1, 0, max_ray_x_, 0},
                              {1, 0, max_ray_x_, 0},
                              {0, -1, max_ray_y_, 0},
                              {0, 1, max_ray_y_, 0}};
  for (const ClipPlane& plane : planes) {
    clipped = Clip(clipped, plane);
    if (clipped.empty()) return false;
  }
  const CameraModel& m = camera_.model;
  double lo_x = 1e18, lo_y = 1e18, hi_x = -1e18, hi_y = -1e18;
  constexpr int kSamplesPerEdge = 12;
  for (size_t i = 0; i < clipped.size(); ++i) {
    const Eigen::Vector3d& a = clipped[i];
    const Eigen::Vector3d& b = clipped[(i + 1) % clipped.size()];
    for (int k = 0; k < kSamplesPerEdge; ++k) {
      const auto px = m.Project(a + (b - a) * (static_cast<double>(k) / kSamplesPerEdge));
      if (!px) continue;
      lo_x = std::min(lo_x, px->x());
      lo_y = std::min(lo_y, px->y());
      hi_x = std::max(hi_x, px->x());
      hi_y = std::max(hi_y, px->y());
    }
  }
  constexpr double kMarginPx = 3.0;
  *x0 = std::max(0, static_cast<int>(std::floor(lo_x - kMarginPx)));
  *y0 = std::max(0, static_cast<int>(std::floor(lo_y - kMarginPx)));
  *x1 = std::min(m.width - 1, static_cast<int>(std::ceil(hi_x + kMarginPx)));
  *y1 = std::min(m.height - 1, static_cast<int>(std::ceil(hi_y + kMarginPx)));
  return *x0 <= *x1 && *y0 <= *y1;
}

void CameraRenderer::RasterizeSurfaces(const Eigen::Isometry3d& camera_from_map, Buffers* b) const {
  const CameraModel& m = camera_.model;
  b->surfaces.resize(scene_.surfaces.size());
  for (size_t index = 0; index < scene_.surfaces.size(); ++index) {
    const Surface& s = scene_.surfaces[index];
    const Eigen::Vector3d o = camera_from_map * s.origin;
    const Eigen::Vector3d u_axis = camera_from_map.linear() * s.axis_u;
    const Eigen::Vector3d v_axis = camera_from_map.linear() * s.axis_v;
    const Eigen::Vector3d n = u_axis.cross(v_axis);
    const double plane_offset = n.dot(o);
    b->surfaces[index] = {u_axis, v_axis, n, plane_offset, o.dot(u_axis), o.dot(v_axis)};
    if (std::abs(plane_offset) < 1e-9) continue;  // Seen edge-on.
    int x0 = 0, y0 = 0, x1 = m.width - 1, y1 = m.height - 1;
    if (s.bounded()) {
      const std::vector<Eigen::Vector3d> quad{
          o, o + s.extent_u * u_axis, o + s.extent_u * u_axis + s.extent_v * v_axis, o + s.extent_v * v_axis};
      if (!PixelBounds(quad, &x0, &y0, &x1, &y1)) continue;
    }
    const double ou = o.dot(u_axis), ov = o.dot(v_axis);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const size_t p = static_cast<size_t>(y) * m.width + x;
        const Eigen::Vector2f& r = rays_[p];
        const double denom = n.x() * r.x() + n.y() * r.y() + n.z();
        if (std::abs(denom) < 1e-12) continue;
        const double t = plane_offset / denom;
        if (!(t > kNear) || t >= b->depth[p]) continue;
        const double u = t * (u_axis.x() * r.x() + u_axis.y() * r.y() + u_axis.z()) - ou;
        const double v = t * (v_axis.x() * r.x() + v_axis.y() * r.y() + v_axis.z()) - ov;
        if (!s.Contains(u, v)) continue;
        b->depth[p] = static_cast<float>(t);
        b->surface[p] = static_cast<int32_t>(index);
      }
    }
  }
}

void CameraRenderer::ShadeSurfaces(Buffers* b) const {
  const CameraModel& m = camera_.model;
  for (size_t p = 0; p < b->surface.size(); ++p) {
    const int32_t index = b->surface[p];
    if (index < 0) continue;
    const Surface& s = scene_.surfaces[index];
    const Buffers::SurfaceInCamera& c = b->surfaces[index];
    const Eigen::Vector3d ray(rays_[p].x(), rays_[p].y(), 1.0);
    const double t = b->depth[p];
    const Eigen::Vector3d point = t * ray;
    const double ray_norm = ray.norm();
    const double cos_incidence = std::abs(c.normal.dot(ray)) / ray_norm;
    const double footprint = t * ray_norm / m.fx / std::max(0.15, cos_incidence);
    b->intensity[p] = static_cast<float>(
        s.light * Texture(s, point.dot(c.u_axis) - c.origin_u, point.dot(c.v_axis) - c.origin_v, footprint));
  }
}

void CameraRenderer::CompositeTags(const Eigen::Isometry3d& camera_from_map, Buffers* b) const {
  const CameraModel& m = camera_.model;
  const int n_ss = camera_.antialias;
  // An n-rooks (Hammersley) pattern: every sample has its own row and column,
  // so an edge along the pixel grid moves the pixel's value in steps of
  // 1/n_ss^2 px, not 1/n_ss px (a 4 x 4 grid biased corners by 0.07 px RMS).
  std::vector<Eigen::Vector2d> subpixels;
  const int samples = n_ss * n_ss;
  for (int k = 0; k < samples; ++k) {
    double inverse = 0.0, digit = 0.5;
    for (int bits = k; bits > 0; bits >>= 1, digit *= 0.5) inverse += (bits & 1) * digit;
    subpixels.emplace_back((k + 0.5) / samples - 0.5, inverse + 0.5 / samples - 0.5);
  }
  for (const SceneTag& tag : scene_.tags) {
    const Eigen::Isometry3d camera_from_tag = camera_from_map * tag.map_from_tag;
    const Eigen::Vector3d centre = camera_from_tag.translation();
    const Eigen::Vector3d ex = camera_from_tag.linear().col(0);
    const Eigen::Vector3d ey = camera_from_tag.linear().col(1);
    const Eigen::Vector3d n = camera_from_tag.linear().col(2);
    const double plane_offset = n.dot(centre);
    if (!(plane_offset < -1e-6)) continue;  // The printed face looks away.
    const double half = tag.plate_half_width();
    const double half_bitmap = 0.5 * tag.total_width * tag.cell_m;
    const std::vector<Eigen::Vector3d> plate{centre + half * (-ex - ey), centre + half * (ex - ey),
                                             centre + half * (ex + ey), centre + half * (-ex + ey)};
    int x0, y0, x1, y1;
    if (!PixelBounds(plate, &x0, &y0, &x1, &y1)) continue;
    const double light = FaceLight(tag.map_from_tag.linear().col(2));
    auto albedo_at = [&](double tx, double ty) {
      return light * (kTagBlack + (kTagWhite - kTagBlack) * tag.Sample(tx, ty));
    };
    // Where the tag's own edges are: distance to the nearest cell line.
    auto near_edge = [&](double coordinate, double margin) {
      if (std::abs(std::abs(coordinate) - half) < margin) return true;
      if (std::abs(coordinate) > half_bitmap + margin) return false;
      const double cells = (coordinate + half_bitmap) / tag.cell_m;
      const double fraction = cells - std::floor(cells);
      return std::min(fraction, 1.0 - fraction) * tag.cell_m < margin;
    };
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const size_t p = static_cast<size_t>(y) * m.width + x;
        const Eigen::Vector3d ray(rays_[p].x(), rays_[p].y(), 1.0);
        const double denom = n.dot(ray);
        if (!(denom < -1e-12)) continue;
        const double t = plane_offset / denom;
        if (!(t > kNear)) continue;
        // Something in front of the tag (not the face it is glued to).
        if (b->depth[p] < t - 1e-3) continue;
        const Eigen::Vector3d local = t * ray - centre;
        const double tx = local.dot(ex), ty = local.dot(ey);
        const double footprint = t * ray.norm() / m.fx / std::max(0.05, -denom / ray.norm());
        const double margin = 1.5 * footprint;
        if (std::abs(tx) > half + margin || std::abs(ty) > half + margin) continue;
        if (!near_edge(tx, margin) && !near_edge(ty, margin)) {
          b->intensity[p] = static_cast<float>(albedo_at(tx, ty));
          continue;
        }
        // Box-filter the pixel with n_ss^2 exact rays.
        const double background = b->intensity[p];
        double sum = 0.0;
        for (const Eigen::Vector2d& offset : subpixels) {
          const auto sub_ray = m.Unproject(Eigen::Vector2d(x, y) + offset);
          double value = background;
          if (sub_ray) {
            const double sub_denom = n.dot(*sub_ray);
            if (sub_denom < -1e-12) {
              const double st = plane_offset / sub_denom;
              const Eigen::Vector3d sl = st * *sub_ray - centre;
              const double sx = sl.dot(ex), sy = sl.dot(ey);
              if (st > kNear && std::abs(sx) <= half && std::abs(sy) <= half) value = albedo_at(sx, sy);
            }
          }
          sum += value;
        }
        b->intensity[p] = static_cast<float>(sum / samples);
      }
    }
  }
}

namespace {

std::vector<TagProjection> ProjectWithDepth(const Scene& scene, const CameraModel& m,
                                            const Eigen::Isometry3d& camera_from_map,
                                            const std::vector<float>& depth) {
  std::vector<TagProjection> out;
  for (const SceneTag& tag : scene.tags) {
    const Eigen::Isometry3d camera_from_tag = camera_from_map * tag.map_from_tag;
    TagProjection projection;
    projection.id = tag.id;
    projection.distance_m = camera_from_tag.translation().norm();
    const bool facing = camera_from_tag.linear().col(2).dot(camera_from_tag.translation()) < 0.0;
    bool visible = facing;
    const auto corners_in_tag = tagdb::TagCornersInTag(tag.size_m);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d corner = camera_from_tag * corners_in_tag[i];
      const auto px = m.Project(corner);
      if (!px) {
        visible = false;
        projection.corners_px[i] = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      projection.corners_px[i] = *px;
      if (!m.Contains(*px, 1.0)) {
        visible = false;
        continue;
      }
      const int x = static_cast<int>(std::lround(px->x())), y = static_cast<int>(std::lround(px->y()));
      if (depth[static_cast<size_t>(y) * m.width + x] < corner.z() - 0.01) visible = false;
    }
    projection.visible = visible;
    out.push_back(projection);
  }
  return out;
}

}  // namespace

std::vector<TagProjection> CameraRenderer::ProjectTags(const Eigen::Isometry3d& map_from_camera) const {
  Buffers buffers(camera_.model.width, camera_.model.height);
  const Eigen::Isometry3d camera_from_map = map_from_camera.inverse();
  RasterizeSurfaces(camera_from_map, &buffers);
  return ProjectWithDepth(scene_, camera_.model, camera_from_map, buffers.depth);
}

ImageEffects CameraRenderer::DrawEffects(double yaw_rate_radps, std::mt19937_64& rng) const {
  ImageEffects effects;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  effects.gain = std::exp(camera_.exposure_jitter * unit(rng));
  effects.blur_sigma_px =
      camera_.blur_sigma_min_px + (camera_.blur_sigma_max_px - camera_.blur_sigma_min_px) * uniform(rng);
  // Turning left moves the scene right in the image.
  effects.motion_blur_px = camera_.model.fx * yaw_rate_radps * camera_.exposure_s;
  return effects;
}

GrayImage CameraRenderer::Render(const Eigen::Isometry3d& map_from_camera, const ImageEffects& effects,
                                 std::mt19937_64& rng, std::vector<TagProjection>* projections) const {
  const CameraModel& m = camera_.model;
  Buffers buffers(m.width, m.height);
  const Eigen::Isometry3d camera_from_map = map_from_camera.inverse();
  RasterizeSurfaces(camera_from_map, &buffers);
  if (projections) *projections = ProjectWithDepth(scene_, m, camera_from_map, buffers.depth);
  ShadeSurfaces(&buffers);
  CompositeTags(camera_from_map, &buffers);

  cv::Mat linear(m.height, m.width, CV_32F, buffers.intensity.data());
  cv::Mat dn;
  linear.convertTo(dn, CV_32F, effects.gain * kFullScaleDn);
  const double half_diagonal = 0.5 * std::hypot(m.width, m.height);
  for (int y = 0; y < m.height; ++y) {
    float* row = dn.ptr<float>(y);
    for (int x = 0; x < m.width; ++x) {
      const double r = std::hypot(x - m.cx, y - m.cy) / half_diagonal;
      row[x] *= static_cast<float>(1.0 - camera_.vignetting * r * r);
    }
  }
  const double smear = std::abs(effects.motion_blur_px);
  if (smear > 0.5) {
    // Box kernel of fractional length `smear` along the image rows.
    const int half_width = static_cast<int>(std::ceil(0.5 * smear));
    cv::Mat kernel(1, 2 * half_width + 1, CV_32F, cv::Scalar(0.0f));
    for (int i = -half_width; i <= half_width; ++i) {
      const double lo = std::max(i - 0.5, -0.5 * smear), hi = std::min(i + 0.5, 0.5 * smear);
      kernel.at<float>(0, i + half_width) = static_cast<float>(std::max(0.0, hi - lo) / smear);
    }
    cv::filter2D(dn, dn, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  }
  if (effects.blur_sigma_px > 0.05) cv::GaussianBlur(dn, dn, cv::Size(0, 0), effects.blur_sigma_px);

  GrayImage image;
  image.width = m.width;
  image.height = m.height;
  image.pixels.resize(static_cast<size_t>(m.width) * m.height);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int y = 0; y < m.height; ++y) {
    const float* row = dn.ptr<float>(y);
    for (int x = 0; x < m.width; ++x) {
      double v = row[x];
      if (effects.sensor_noise) {
        v += std::sqrt(camera_.read_noise_dn * camera_.read_noise_dn +
                       camera_.shot_noise_gain * std::max(0.0, v)) *
             unit(rng);
      }
      image.pixels[static_cast<size_t>(y) * m.width + x] =
          static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return image;
}

}  // namespace twintag::sim
