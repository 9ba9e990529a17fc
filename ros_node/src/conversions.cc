#include "conversions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twintag/rosmsg/scan_grid.h"

namespace twintag::ros_node {

Pose2 PoseFromMsg(const geometry_msgs::Pose& pose) {
  const auto& q = pose.orientation;
  return Pose2::FromIsometry3(
      IsometryFromTranslationQuaternion(Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z),
                                        Eigen::Vector4d(q.x, q.y, q.z, q.w)));
}

geometry_msgs::Pose PoseToMsg(const Pose2& pose) {
  geometry_msgs::Pose out;
  out.position.x = pose.x;
  out.position.y = pose.y;
  out.orientation.z = std::sin(0.5 * pose.yaw);
  out.orientation.w = std::cos(0.5 * pose.yaw);
  return out;
}

Eigen::Isometry3d IsometryFromMsg(const geometry_msgs::Transform& transform) {
  const auto& q = transform.rotation;
  return IsometryFromTranslationQuaternion(
      Eigen::Vector3d(transform.translation.x, transform.translation.y, transform.translation.z),
      Eigen::Vector4d(q.x, q.y, q.z, q.w));
}

geometry_msgs::Transform TransformToMsg(const Pose2& pose) {
  const geometry_msgs::Pose p = PoseToMsg(pose);
  geometry_msgs::Transform out;
  out.translation.x = p.position.x;
  out.translation.y = p.position.y;
  out.rotation = p.orientation;
  return out;
}

Eigen::Matrix3d CovarianceFromMsg(const boost::array<double, 36>& covariance) {
  constexpr int kIndex[3] = {0, 1, 5};  // x, y, yaw in the 6x6.
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = covariance[kIndex[r] * 6 + kIndex[c]];
  }
  return out;
}

boost::array<double, 36> CovarianceToMsg(const Eigen::Matrix3d& covariance) {
  constexpr int kIndex[3] = {0, 1, 5};
  boost::array<double, 36> out;
  out.fill(0.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[kIndex[r] * 6 + kIndex[c]] = covariance(r, c);
  }
  return out;
}

std::string ScanFromMsg(const sensor_msgs::LaserScan& message, const Eigen::Isometry3d& base_from_laser,
                        LaserSpec* laser, Scan* scan, long* invalid_readings) {
  const int beams = static_cast<int>(message.ranges.size());
  if (beams < 2) return "fewer than 2 ranges";
  if (!std::isfinite(message.angle_min) || !std::isfinite(message.angle_increment) ||
      message.angle_increment == 0.0f)
    return "angle_min or angle_increment is not a usable number";
  if (!(message.range_max > 0.0f) || !std::isfinite(message.range_max)) return "range_max is not positive";
  const bool mirrored = base_from_laser.linear()(2, 2) < 0.0;
  double angle_min = rosmsg::AngleFromFloat(message.angle_min);
  double increment = rosmsg::AngleFromFloat(message.angle_increment);
  if (increment < 0.0) return "angle_increment is negative";
  rosmsg::RangeCounts counts;
  scan->ranges_m.resize(beams);
  for (int i = 0; i < beams; ++i) {
    scan->ranges_m[i] =
        rosmsg::ConvertRange(message.ranges[i], message.range_min, message.range_max, &counts);
  }
  if (mirrored) {
    // Upside down: bearing b in the laser is -b about the base's up axis.
    std::reverse(scan->ranges_m.begin(), scan->ranges_m.end());
    angle_min = -(angle_min + increment * (beams - 1));
  }
  if (invalid_readings != nullptr) *invalid_readings += counts.invalid;
  laser->base_from_laser = Pose2::FromIsometry3(base_from_laser);
  laser->height_m = base_from_laser.translation().z();
  laser->angle_min_rad = angle_min;
  laser->angle_increment_rad = increment;
  laser->beams = beams;
  laser->range_min_m = rosmsg::FloatAsDecimal(message.range_min);
  laser->range_max_m = rosmsg::FloatAsDecimal(message.range_max);
  return "";
}

void GridToMsg(const mapping::OccupancyGrid& grid, nav_msgs::OccupancyGrid* message) {
  message->info.resolution = static_cast<float>(grid.resolution());
  message->info.width = static_cast<uint32_t>(grid.width());
  message->info.height = static_cast<uint32_t>(grid.height());
  message->info.origin = PoseToMsg(grid.origin());
  // Both row-major from the origin cell.
  message->data.assign(grid.cells().begin(), grid.cells().end());
}

mapping::OccupancyGrid GridFromMsg(const nav_msgs::OccupancyGrid& message) {
  if (message.info.width == 0 || message.info.height == 0)
    throw std::invalid_argument("info.width/height is 0");
  if (!(message.info.resolution > 0.0f)) throw std::invalid_argument("info.resolution is not positive");
  if (message.data.size() != static_cast<size_t>(message.info.width) * message.info.height)
    throw std::invalid_argument("data has " + std::to_string(message.data.size()) + " cells for " +
                                std::to_string(message.info.width) + " x " +
                                std::to_string(message.info.height));
  mapping::OccupancyGrid grid(static_cast<int>(message.info.width), static_cast<int>(message.info.height),
                              message.info.resolution, PoseFromMsg(message.info.origin));
  for (size_t i = 0; i < message.data.size(); ++i) {
    const int8_t v = message.data[i];
    grid.mutable_cells()[i] = v < 0 ? -1 : std::min<int8_t>(v, 100);
  }
  return grid;
}

}  // namespace twintag::ros_node
