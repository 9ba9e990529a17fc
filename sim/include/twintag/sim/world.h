#pragma once
// The simulator's world file (format twintag-world, version 1): static
// geometry, tags on equipment faces, the robot's path and sensor settings.
// Documented in docs/worlds.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/dataset.h"
#include "twintag/common/pose2.h"

namespace twintag::sim {

struct Wall {
  std::vector<Eigen::Vector2d> points;  // A polyline in the map frame.
  bool closed = false;
  double height_m = 3.0;
  double shade = 0.65;  // Mean albedo of the surface texture.
};

// Box faces in the box's own frame: front +x, back -x, left +y, right -y.
enum class BoxFace { kFront, kBack, kLeft, kRight };

// Tags side by side on one face; neighbours in the list form truth pairs.
struct TagGroup {
  BoxFace face = BoxFace::kFront;
  std::vector<int> ids;
  std::vector<double> offsets_m;  // Along the face, + to the viewer's right.
  double height_m = 0.6;          // Tag centres above the floor.
  double size_m = 0.16;
};

struct Box {
  std::string name;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Ones();  // Along box x, box y.
  double yaw_rad = 0.0;
  double height_m = 1.0;
  double shade = 0.45;
  std::vector<TagGroup> tags;
};

struct Polygon {
  std::vector<Eigen::Vector2d> points;  // Simple polygon, either winding.
  double height_m = 1.0;
  double shade = 0.5;
};

struct Waypoint {
  enum class Kind { kPass, kStop, kKidnap };
  Kind kind = Kind::kPass;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::optional<double> yaw_rad;  // Heading to take at a stop (or omni pass).
  double stop_s = 0.0;
  Pose2 kidnap_to;         // kKidnap: where the robot is put down.
  double carried_s = 2.0;  // kKidnap: time between pick-up and put-down.
  int source_index = 0;    // Index in robot.path, for messages.
};

struct RobotSpec {
  DriveType drive = DriveType::kDiff;
  Pose2 start;
  double max_speed_mps = 0.6;
  double max_yaw_rate_radps = 0.8;
  double max_accel_mps2 = 0.5;
  double max_yaw_accel_radps2 = 1.5;
  double corner_radius_m = 0.6;  // Pass-through waypoints are cut this close.
  double radius_m = 0.25;        // Footprint, for the collision check.
  int repeat = 1;
  std::vector<Waypoint> path;
};

struct LaserSim {
  LaserSpec spec;
  double rate_hz = 12.5;
  double range_noise_m = 0.01;           // Gaussian, per beam.
  double no_return_probability = 0.002;  // Written as inf.
  double invalid_probability = 0.001;    // Written as nan.
};

// Odometry error model. Variances grow linearly with the motion (a random
// walk), so the statistics do not depend on the integration rate.
struct OdometryNoise {
  double trans_per_sqrt_m = 0.02;     // Std of translation error over 1 m.
  double trans_per_sqrt_rad = 0.005;  // Translation error per sqrt(rad) turned.
  double rot_per_sqrt_rad = 0.01;     // Std of heading error over 1 rad turned.
  double rot_per_sqrt_m = 0.005;      // Heading error per sqrt(m) travelled.
  double scale_bias = 0.01;           // Systematic: reported = (1 + b) * true distance.
  double yaw_bias_per_m = 0.001;      // Systematic heading drift, rad per m.
};

struct OdometrySim {
  double rate_hz = 50.0;
  OdometryNoise noise;
};

// The paper's Logitech C920 at 1280 x 720: 78 deg diagonal field of view and
// plumb_bob coefficients typical of its calibrations.
CameraModel DefaultC920Model();
// Optical frame (x right, y down, z forward) at `position_in_base`, looking
// along base x turned by yaw (left positive) and pitch (up positive).
Eigen::Isometry3d ForwardCameraMount(const Eigen::Vector3d& position_in_base, double yaw_rad = 0.0,
                                     double pitch_rad = 0.0);

struct CameraSim {
  bool enabled = true;
  CameraModel model = DefaultC920Model();
  Eigen::Isometry3d base_from_camera = ForwardCameraMount(Eigen::Vector3d(0.15, 0.0, 0.45));
  double rate_hz = 3.0;
  double time_offset_s = 0.05;  // First image after the start.
  double exposure_s = 0.015;    // For motion blur.
  double blur_sigma_min_px = 0.5;
  double blur_sigma_max_px = 0.9;
  double read_noise_dn = 1.5;
  double shot_noise_gain = 0.04;  // Variance (DN^2) per DN of signal.
  double exposure_jitter = 0.15;  // Log-normal sigma of the per-image gain.
  double vignetting = 0.25;
  int antialias = 4;                 // Supersamples per pixel side on tags.
  std::string image_format = "png";  // png or jpg.
  int jpeg_quality = 95;
};

struct World {
  std::string name;
  std::string source_file;
  TagSpec tags;                // Family and default size.
  double tag_margin_m = 0.01;  // White paper beyond the bitmap's white ring.
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Polygon> polygons;
  double floor_shade = 0.4;
  double ceiling_height_m = 0.0;  // 0 = open (no ceiling rendered).
  RobotSpec robot;
  LaserSim laser;
  OdometrySim odometry;
  CameraSim camera;
  int default_seed = 1;
};

// Parses the world file; with `variant`, the world's variants.<variant> map
// is deep-merged over the file first. Throws InputError.
World ReadWorld(const std::string& path, const std::string& variant = "");

// Map-frame pose of a tag (tag frame: x right, y up, z out of the face).
Eigen::Isometry3d MapFromTag(const Box& box, const TagGroup& group, size_t index);

}  // namespace twintag::sim
