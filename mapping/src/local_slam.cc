#include "local_slam.h"

#include <cmath>

namespace twintag::mapping {

namespace {

std::vector<Eigen::Vector2f> Transform(const Pose2& pose, const std::vector<Eigen::Vector2f>& points) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((pose * p.cast<double>()).cast<float>());
  return out;
}

}  // namespace

LocalSlam::LocalSlam(const MapBuilderOptions& options, const LaserSpec& laser)
    : options_(options), laser_in_base_(laser.base_from_laser.translation().cast<float>()) {}

LocalNode LocalSlam::AddScan(int node, const FilteredScan& scan, const Pose2& odom_delta) {
  const Pose2 predicted = node == 0 ? Pose2() : local_[node - 1] * odom_delta;
  LocalNode out{predicted, false};
  if (!active_.empty() && submaps_[active_.front()]->insertions >= 2) {
    const ProbabilityGrid& grid = submaps_[active_.front()]->grid;
    const MatchResult coarse = MatchCorrelative(grid, scan.hits_in_base, predicted, options_.local_search);
    if (coarse.status == MatchStatus::kOk) {
      const MatchResult fine =
          RefineMatch(grid, scan.hits_in_base, coarse.map_from_base, predicted, options_.refine);
      if (fine.status == MatchStatus::kOk && fine.score >= options_.local_search.min_score) {
        out.local_from_base = fine.map_from_base;
        out.matched = true;
      }
    }
  }
  local_.push_back(out.local_from_base);
  const Pose2 since = last_inserted_.inverse() * out.local_from_base;
  if (!inserted_any_ || std::hypot(since.x, since.y) >= options_.insert_min_distance_m ||
      std::abs(since.yaw) >= options_.insert_min_angle_rad) {
    Insert(node, scan);
  }
  return out;
}

void LocalSlam::Insert(int node, const FilteredScan& scan) {
  const Pose2& pose = local_[node];
  if (active_.empty() || submaps_[active_.back()]->insertions >= options_.scans_per_submap / 2) {
    submaps_.push_back(std::make_unique<Submap>(options_.grid));
    submaps_.back()->anchor_node = node;
    active_.push_back(static_cast<int>(submaps_.size()) - 1);
  }
  const auto hits = Transform(pose, scan.hits_in_base);
  const auto misses = Transform(pose, scan.misses_in_base);
  const Eigen::Vector2f sensor = (pose * laser_in_base_.cast<double>()).cast<float>();
  for (int s : active_) {
    Submap& submap = *submaps_[s];
    submap.grid.InsertScan(hits, misses, sensor);
    submap.center_in_local =
        (submap.center_in_local * submap.insertions + pose.translation()) / (submap.insertions + 1);
    ++submap.insertions;
    submap.last_node = node;
  }
  if (submaps_[active_.front()]->insertions >= options_.scans_per_submap) {
    submaps_[active_.front()]->grid.Finish();
    active_.pop_front();
  }
  last_inserted_ = pose;
  inserted_any_ = true;
}

}  // namespace twintag::mapping
