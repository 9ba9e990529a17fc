#include "twintag/sim/lidar_simulator.h"

#include <cmath>
#include <limits>

namespace twintag::sim {

LidarSimulator::LidarSimulator(const World& world, const LaserSim& laser)
    : laser_(laser), segments_(ObstacleSegments(world, laser.spec.height_m)) {}

double LidarSimulator::CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment2& s : segments_) {
    const Eigen::Vector2d edge = s.b - s.a;
    const double denom = direction.x() * edge.y() - direction.y() * edge.x();
    if (std::abs(denom) < 1e-15) continue;  // Parallel.
    const Eigen::Vector2d w = s.a - origin;
    const double t = (w.x() * edge.y() - w.y() * edge.x()) / denom;
    const double u = (w.x() * direction.y() - w.y() * direction.x()) / denom;
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) best = t;
  }
  return best;
}

Scan LidarSimulator::Simulate(double t, const Pose2& map_from_base, std::mt19937_64& rng) const {
  const LaserSpec& spec = laser_.spec;
  const Pose2 map_from_laser = map_from_base * spec.base_from_laser;
  std::normal_distribution<double> noise(0.0, laser_.range_noise_m);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Scan scan;
  scan.t = t;
  scan.ranges_m.resize(spec.beams);
  for (int i = 0; i < spec.beams; ++i) {
    const double bearing = map_from_laser.yaw + spec.BearingOf(i);
    const double exact = CastRay(map_from_laser.translation(), {std::cos(bearing), std::sin(bearing)});
    // Draw every random number for every beam so streams stay aligned.
    const double n = noise(rng);
    const double u_return = uniform(rng);
    const double u_valid = uniform(rng);
    double r = exact + n;
    if (!std::isfinite(exact) || r > spec.range_max_m || u_return < laser_.no_return_probability) {
      r = std::numeric_limits<double>::infinity();
    } else if (r < spec.range_min_m || u_valid < laser_.invalid_probability) {
      r = std::numeric_limits<double>::quiet_NaN();
    }
    scan.ranges_m[i] = static_cast<float>(r);
  }
  return scan;
}

}  // namespace twintag::sim
