#include "twintag/sim/world.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "twintag/common/angles.h"
#include "twintag/common/config.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::sim {

namespace {

constexpr double kDegToRad = kRadPerDeg;

Eigen::Vector2d ReadPoint(const ConfigNode& node) {
  const std::vector<double> v = node.AsDoubles(2);
  return {v[0], v[1]};
}

std::vector<Eigen::Vector2d> ReadPoints(const ConfigNode& node, const std::string& key, size_t min_count) {
  std::vector<Eigen::Vector2d> points;
  for (const ConfigNode& p : node.Sequence(key)) points.push_back(ReadPoint(p));
  if (points.size() < min_count) {
    node.Fail(key, "needs at least " + std::to_string(min_count) + " points");
  }
  return points;
}

double Positive(const ConfigNode& node, const std::string& key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v > 0.0)) node.Fail(key, "must be positive");
  return v;
}

double NonNegative(const ConfigNode& node, const std::string& key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v >= 0.0)) node.Fail(key, "must be >= 0");
  return v;
}

// A positive value with a sanity ceiling, so a typo cannot ask for a
// billion images or beams.
double Bounded(const ConfigNode& node, const std::string& key, double fallback, double max) {
  const double v = Positive(node, key, fallback);
  if (v > max) node.Fail(key, "must be at most " + std::to_string(static_cast<long>(max)));
  return v;
}

double Probability(const ConfigNode& node, const std::string& key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v >= 0.0 && v < 1.0)) node.Fail(key, "must be in [0, 1)");
  return v;
}

double Shade(const ConfigNode& node, double fallback) {
  const double v = node.GetDouble("shade", fallback);
  if (!(v > 0.0 && v <= 1.0)) node.Fail("shade", "must be in (0, 1]");
  return v;
}

BoxFace ParseFace(const ConfigNode& node) {
  const std::string face = node.GetString("face");
  if (face == "front") return BoxFace::kFront;
  if (face == "back") return BoxFace::kBack;
  if (face == "left") return BoxFace::kLeft;
  if (face == "right") return BoxFace::kRight;
  node.Fail("face", "expected front, back, left or right, got '" + face + "'");
}

TagGroup ParseTagGroup(const ConfigNode& node, const World& world) {
  TagGroup group;
  group.face = ParseFace(node);
  group.ids = node.GetInts("ids");
  if (group.ids.empty()) node.Fail("ids", "needs at least one tag id");
  group.offsets_m = node.GetDoubles("offsets", group.ids.size());
  group.height_m = Positive(node, "height", 0.6);
  group.size_m = Positive(node, "size", world.tags.size_m);
  node.CheckAllKeysUsed();
  return group;
}

Box ParseBox(const ConfigNode& node, const World& world) {
  Box box;
  box.name = node.GetString("name", "box");
  const std::vector<double> center = node.GetDoubles("center", 2);
  box.center = {center[0], center[1]};
  const std::vector<double> size = node.GetDoubles("size", 2);
  box.size = {size[0], size[1]};
  if (!(box.size.x() > 0.0 && box.size.y() > 0.0)) node.Fail("size", "must be positive");
  box.yaw_rad = node.GetDouble("yaw_deg", 0.0) * kDegToRad;
  box.height_m = Positive(node, "height", 1.0);
  box.shade = Shade(node, 0.45);
  if (node.Has("tags")) {
    for (const ConfigNode& group : node.Sequence("tags")) box.tags.push_back(ParseTagGroup(group, world));
  }
  node.CheckAllKeysUsed();
  return box;
}

void ParseLaser(const ConfigNode& node, LaserSim* laser) {
  LaserSpec& spec = laser->spec;
  laser->rate_hz = Bounded(node, "rate", 12.5, 100.0);
  if (node.Has("base_from_laser")) {
    const std::vector<double> v = node.GetDoubles("base_from_laser", 3);
    spec.base_from_laser = {v[0], v[1], v[2]};
  }
  spec.height_m = Positive(node, "height", 0.3);
  const double fov = Positive(node, "fov_deg", 270.0) * kDegToRad;
  spec.angle_increment_rad = Positive(node, "increment_deg", 0.5) * kDegToRad;
  if (fov / spec.angle_increment_rad > 20000.0) node.Fail("increment_deg", "gives more than 20000 beams");
  spec.beams = static_cast<int>(std::lround(fov / spec.angle_increment_rad)) + 1;
  if (fov > 2.0 * kPi + 1e-9) node.Fail("fov_deg", "must be at most 360");
  if (fov >= 2.0 * kPi - 1e-9) spec.beams -= 1;  // A full circle does not repeat its first beam.
  spec.angle_min_rad = -0.5 * spec.angle_increment_rad * (spec.beams - 1);
  spec.range_min_m = NonNegative(node, "range_min", 0.05);
  spec.range_max_m = Positive(node, "range_max", 30.0);
  laser->range_noise_m = NonNegative(node, "range_noise", 0.01);
  laser->no_return_probability = Probability(node, "no_return_probability", 0.002);
  laser->invalid_probability = Probability(node, "invalid_probability", 0.001);
  node.CheckAllKeysUsed();
  if (const std::string why = spec.Validate(); !why.empty()) node.Fail("", why);
}

void ParseOdometry(const ConfigNode& node, OdometrySim* odometry) {
  odometry->rate_hz = Bounded(node, "rate", 50.0, 200.0);
  OdometryNoise& n = odometry->noise;
  n.trans_per_sqrt_m = NonNegative(node, "trans_per_sqrt_m", n.trans_per_sqrt_m);
  n.trans_per_sqrt_rad = NonNegative(node, "trans_per_sqrt_rad", n.trans_per_sqrt_rad);
  n.rot_per_sqrt_rad = NonNegative(node, "rot_per_sqrt_rad", n.rot_per_sqrt_rad);
  n.rot_per_sqrt_m = NonNegative(node, "rot_per_sqrt_m", n.rot_per_sqrt_m);
  n.scale_bias = node.GetDouble("scale_bias", n.scale_bias);
  if (std::abs(n.scale_bias) >= 0.5) node.Fail("scale_bias", "must be within (-0.5, 0.5)");
  n.yaw_bias_per_m = node.GetDouble("yaw_bias_per_m", n.yaw_bias_per_m);
  node.CheckAllKeysUsed();
}

void ParseCamera(const ConfigNode& node, CameraSim* camera) {
  camera->enabled = node.GetBool("enabled", true);
  camera->rate_hz = Bounded(node, "rate", 3.0, 60.0);
  camera->time_offset_s = NonNegative(node, "time_offset", 0.05);
  const int width = node.GetInt("width", 1280);
  const int height = node.GetInt("height", 720);
  if (width <= 0 || width > 8192) node.Fail("width", "must be in 1..8192");
  if (height <= 0 || height > 8192) node.Fail("height", "must be in 1..8192");
  const double fov = Positive(node, "diagonal_fov_deg", 78.0);
  if (fov >= 170.0) node.Fail("diagonal_fov_deg", "must be below 170");
  const CameraModel defaults = DefaultC920Model();
  camera->model = CameraFromDiagonalFov(width, height, fov * kDegToRad);
  camera->model.name = node.GetString("name", defaults.name);
  camera->model.distortion = defaults.distortion;
  if (node.Has("distortion")) {
    const std::vector<double> d = node.GetDoubles("distortion", 5);
    for (int i = 0; i < 5; ++i) camera->model.distortion[i] = d[i];
  }
  // The radial model must be invertible over the whole image (and a little
  // beyond), or the renderer could not trace each pixel's ray.
  const CameraModel& m = camera->model;
  const double corner_radius = 1.1 * std::hypot(0.5 * m.width / m.fx, 0.5 * m.height / m.fy);
  for (double r = 0.0;; r += 1e-3) {
    const double r2 = r * r;
    const double k1 = m.distortion[0], k2 = m.distortion[1], k3 = m.distortion[4];
    const double distorted = r * (1.0 + r2 * (k1 + r2 * (k2 + r2 * k3)));
    if (distorted >= corner_radius) break;
    const double slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + 7.0 * r2 * k3));
    if (slope <= 0.0 || r > 10.0) node.Fail("distortion", "radial distortion folds over inside the image");
  }
  const std::vector<double> position =
      node.Has("position") ? node.GetDoubles("position", 3) : std::vector<double>{0.15, 0.0, 0.45};
  camera->base_from_camera =
      ForwardCameraMount({position[0], position[1], position[2]}, node.GetDouble("yaw_deg", 0.0) * kDegToRad,
                         node.GetDouble("pitch_deg", 0.0) * kDegToRad);
  camera->exposure_s = NonNegative(node, "exposure", 0.015);
  camera->blur_sigma_min_px = NonNegative(node, "blur_sigma_min", 0.5);
  camera->blur_sigma_max_px = NonNegative(node, "blur_sigma_max", 0.9);
  if (camera->blur_sigma_max_px < camera->blur_sigma_min_px) {
    node.Fail("blur_sigma_max", "must be >= blur_sigma_min");
  }
  camera->read_noise_dn = NonNegative(node, "read_noise", 1.5);
  camera->shot_noise_gain = NonNegative(node, "shot_noise_gain", 0.04);
  camera->exposure_jitter = NonNegative(node, "exposure_jitter", 0.15);
  camera->vignetting = NonNegative(node, "vignetting", 0.25);
  if (camera->vignetting >= 1.0) node.Fail("vignetting", "must be below 1");
  camera->antialias = node.GetInt("antialias", 4);
  if (camera->antialias < 1 || camera->antialias > 16) node.Fail("antialias", "must be in 1..16");
  camera->image_format = node.GetString("format", "png");
  if (camera->image_format != "png" && camera->image_format != "jpg") {
    node.Fail("format", "expected png or jpg, got '" + camera->image_format + "'");
  }
  camera->jpeg_quality = node.GetInt("jpeg_quality", 95);
  if (camera->jpeg_quality < 1 || camera->jpeg_quality > 100) node.Fail("jpeg_quality", "must be in 1..100");
  node.CheckAllKeysUsed();
  if (const std::string why = camera->model.Validate(); !why.empty()) node.Fail("", why);
}

Waypoint ParseWaypoint(const ConfigNode& node, int index) {
  Waypoint w;
  w.source_index = index;
  if (node.IsSequence()) {
    w.position = ReadPoint(node);
    return w;
  }
  if (!node.IsMap()) node.Fail("", "expected [x, y] or a mapping");
  if (node.Has("kidnap_to")) {
    w.kind = Waypoint::Kind::kKidnap;
    const std::vector<double> v = node.GetDoubles("kidnap_to", 3);
    w.kidnap_to = {v[0], v[1], v[2]};
    w.position = w.kidnap_to.translation();
    w.carried_s = NonNegative(node, "carried", 2.0);
    node.CheckAllKeysUsed();
    return w;
  }
  const std::vector<double> to = node.GetDoubles("to", 2);
  w.position = {to[0], to[1]};
  if (node.Has("yaw_deg")) w.yaw_rad = node.GetDouble("yaw_deg") * kDegToRad;
  w.stop_s = NonNegative(node, "stop", 0.0);
  const bool stop = node.GetBool("stop_here", w.stop_s > 0.0 || w.yaw_rad.has_value());
  w.kind = stop ? Waypoint::Kind::kStop : Waypoint::Kind::kPass;
  node.CheckAllKeysUsed();
  return w;
}

void ParseRobot(const ConfigNode& node, RobotSpec* robot) {
  const std::string drive = node.GetString("drive", "diff");
  if (drive == "omni") {
    robot->drive = DriveType::kOmni;
  } else if (drive == "diff") {
    robot->drive = DriveType::kDiff;
  } else {
    node.Fail("drive", "expected omni or diff, got '" + drive + "'");
  }
  const std::vector<double> start = node.GetDoubles("start", 3);
  robot->start = {start[0], start[1], start[2]};
  robot->max_speed_mps = Positive(node, "max_speed", robot->max_speed_mps);
  robot->max_yaw_rate_radps = Positive(node, "max_yaw_rate", robot->max_yaw_rate_radps);
  robot->max_accel_mps2 = Positive(node, "max_accel", robot->max_accel_mps2);
  robot->max_yaw_accel_radps2 = Positive(node, "max_yaw_accel", robot->max_yaw_accel_radps2);
  robot->corner_radius_m = NonNegative(node, "corner_radius", robot->corner_radius_m);
  robot->radius_m = NonNegative(node, "radius", robot->radius_m);
  robot->repeat = node.GetInt("repeat", 1);
  if (robot->repeat < 1 || robot->repeat > 10000) node.Fail("repeat", "must be in 1..10000");
  const std::vector<ConfigNode> path = node.Sequence("path");
  if (path.empty()) node.Fail("path", "needs at least one waypoint");
  for (size_t i = 0; i < path.size(); ++i) robot->path.push_back(ParseWaypoint(path[i], static_cast<int>(i)));
  node.CheckAllKeysUsed();
}

}  // namespace

CameraModel DefaultC920Model() {
  CameraModel model = CameraFromDiagonalFov(1280, 720, 78.0 * kDegToRad);
  model.name = "c920";
  model.distortion = {0.09, -0.20, 0.0008, -0.0005, 0.08};
  return model;
}

Eigen::Isometry3d ForwardCameraMount(const Eigen::Vector3d& position_in_base, double yaw_rad,
                                     double pitch_rad) {
  Eigen::Matrix3d base_from_optical;
  base_from_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix() *
                 base_from_optical;
  out.translation() = position_in_base;
  return out;
}

Eigen::Isometry3d MapFromTag(const Box& box, const TagGroup& group, size_t index) {
  // Outward normal and face half-depth in the box frame.
  Eigen::Vector2d normal_in_box(1.0, 0.0);
  double half_depth = 0.5 * box.size.x();
  switch (group.face) {
    case BoxFace::kFront:
      break;
    case BoxFace::kBack:
      normal_in_box = {-1, 0};
      half_depth = 0.5 * box.size.x();
      break;
    case BoxFace::kLeft:
      normal_in_box = {0, 1};
      half_depth = 0.5 * box.size.y();
      break;
    case BoxFace::kRight:
      normal_in_box = {0, -1};
      half_depth = 0.5 * box.size.y();
      break;
  }
  const Pose2 map_from_box(box.center.x(), box.center.y(), box.yaw_rad);
  const Eigen::Vector2d normal = map_from_box.rotation() * normal_in_box;
  // A viewer facing the tag looks along -normal; their right is (-n) x z.
  const Eigen::Vector2d right(-normal.y(), normal.x());
  constexpr double kStandoff = 0.002;  // Paper on the face, for a clean depth order.
  const Eigen::Vector2d centre =
      box.center + normal * (half_depth + kStandoff) + right * group.offsets_m[index];
  Eigen::Isometry3d map_from_tag = Eigen::Isometry3d::Identity();
  map_from_tag.linear().col(0) = Eigen::Vector3d(right.x(), right.y(), 0.0);
  map_from_tag.linear().col(1) = Eigen::Vector3d::UnitZ();
  map_from_tag.linear().col(2) = Eigen::Vector3d(normal.x(), normal.y(), 0.0);
  map_from_tag.translation() = Eigen::Vector3d(centre.x(), centre.y(), group.height_m);
  return map_from_tag;
}

namespace {

// The world file with the variant merged in.
ConfigNode LoadWorldNode(const std::string& path, const std::string& variant) {
  ConfigNode root = ConfigNode::LoadFile(path);
  if (!variant.empty()) {
    if (!root.Has("variants") || !root.Child("variants").Has(variant)) {
      throw InputError({path, 0, "variants." + variant}, "world has no variant '" + variant + "'");
    }
    root = ConfigNode::Merge(root, root.Child("variants").Child(variant));
  }
  root.MarkUsed("variants");
  if (root.Has("variants")) {
    for (const std::string& name : root.Child("variants").Keys()) {
      if (!root.Child("variants").Child(name).IsMap())
        root.Child("variants").Fail(name, "expected a mapping");
    }
  }

  return root;
}

void ParseTagsAndFloor(const ConfigNode& root, World* out) {
  World& world = *out;
  if (const auto tags = root.OptionalChild("tags")) {
    world.tags.family = tags->GetString("family", "tag36h11");
    const auto known = tagdb::TagFamily::KnownNames();
    if (std::find(known.begin(), known.end(), world.tags.family) == known.end()) {
      tags->Fail("family", "unknown tag family '" + world.tags.family + "'");
    }
    world.tags.size_m = Positive(*tags, "size", 0.16);
    world.tag_margin_m = NonNegative(*tags, "margin", 0.01);
    tags->CheckAllKeysUsed();
  }
  if (const auto floor = root.OptionalChild("floor")) {
    world.floor_shade = Shade(*floor, 0.4);
    floor->CheckAllKeysUsed();
  }
}

void ParseGeometry(const ConfigNode& root, World* out) {
  World& world = *out;
  if (root.Has("walls")) {
    for (const ConfigNode& node : root.Sequence("walls")) {
      Wall wall;
      wall.points = ReadPoints(node, "points", 2);
      wall.closed = node.GetBool("closed", false);
      wall.height_m = Positive(node, "height", 3.0);
      wall.shade = Shade(node, 0.65);
      node.CheckAllKeysUsed();
      world.walls.push_back(std::move(wall));
    }
  }
  if (root.Has("boxes")) {
    for (const ConfigNode& node : root.Sequence("boxes")) world.boxes.push_back(ParseBox(node, world));
  }
  if (root.Has("polygons")) {
    for (const ConfigNode& node : root.Sequence("polygons")) {
      Polygon polygon;
      polygon.points = ReadPoints(node, "points", 3);
      polygon.height_m = Positive(node, "height", 1.0);
      polygon.shade = Shade(node, 0.5);
      node.CheckAllKeysUsed();
      world.polygons.push_back(std::move(polygon));
    }
  }
}

// Tag ids must be unique and exist in the family.
void CheckTagIds(const World& world, const std::string& path) {
  const auto family = tagdb::TagFamily::Create(world.tags.family);
  std::set<int> ids;
  for (const Box& box : world.boxes) {
    for (const TagGroup& group : box.tags) {
      for (int id : group.ids) {
        if (id < 0 || id >= family->num_codes()) {
          throw InputError({path, 0, "boxes." + box.name + ".tags"},
                           "tag id " + std::to_string(id) + " is not in " + world.tags.family);
        }
        if (!ids.insert(id).second) {
          throw InputError({path, 0, "boxes." + box.name + ".tags"},
                           "duplicate tag id " + std::to_string(id));
        }
      }
    }
  }
}

}  // namespace

World ReadWorld(const std::string& path, const std::string& variant) {
  const ConfigNode root = LoadWorldNode(path, variant);
  World world;
  world.source_file = path;
  const std::string format = root.GetString("format");
  if (format != "twintag-world") root.Fail("format", "expected 'twintag-world', got '" + format + "'");
  const int version = root.GetInt("version");
  if (version != 1) root.Fail("version", "unsupported version " + std::to_string(version));
  world.name = root.GetString("name");
  root.GetString("description", "");
  world.default_seed = root.GetInt("seed", 1);
  ParseTagsAndFloor(root, &world);
  world.ceiling_height_m = NonNegative(root, "ceiling_height", 0.0);
  ParseGeometry(root, &world);
  ParseRobot(root.Child("robot"), &world.robot);
  if (const auto laser = root.OptionalChild("laser")) {
    ParseLaser(*laser, &world.laser);
  } else {
    ParseLaser(ConfigNode::LoadString("{}", path + " (laser defaults)"), &world.laser);
  }
  if (const auto odometry = root.OptionalChild("odometry")) ParseOdometry(*odometry, &world.odometry);
  if (const auto camera = root.OptionalChild("camera")) {
    ParseCamera(*camera, &world.camera);
  } else {
    ParseCamera(ConfigNode::LoadString("{}", path + " (camera defaults)"), &world.camera);
  }
  root.CheckAllKeysUsed();
  CheckTagIds(world, path);
  return world;
}

}  // namespace twintag::sim
