#pragma once
// The map builder's front end: each scan predicted by odometry and matched
// (correlative search, then Ceres) against the older of two overlapping
// active submaps; inserted into both when the robot has moved.

#include <deque>
#include <memory>
#include <vector>

#include "twintag/mapping/map_builder.h"

namespace twintag::mapping {

struct Submap {
  ProbabilityGrid grid;
  int anchor_node = 0;  // The grid lives in the local frame; this node anchors it in the graph.
  int last_node = 0;
  int insertions = 0;
  Eigen::Vector2d center_in_local = Eigen::Vector2d::Zero();
  explicit Submap(const ProbabilityGridOptions& options) : grid(options) {}
};

struct LocalNode {
  Pose2 local_from_base;
  bool matched = false;  // False: the odometry prediction (no submap yet, or the match failed).
};

class LocalSlam {
 public:
  LocalSlam(const MapBuilderOptions& options, const LaserSpec& laser);

  // Node `node`; odom_delta is the odometry from the previous node's scan.
  LocalNode AddScan(int node, const FilteredScan& scan, const Pose2& odom_delta);

  const std::vector<std::unique_ptr<Submap>>& submaps() const { return submaps_; }
  const Pose2& local_from_base(int node) const { return local_[node]; }

 private:
  void Insert(int node, const FilteredScan& scan);

  const MapBuilderOptions& options_;
  Eigen::Vector2f laser_in_base_;
  std::vector<Pose2> local_;
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::deque<int> active_;  // Up to two overlapping submaps; front is the older.
  Pose2 last_inserted_;
  bool inserted_any_ = false;
};

}  // namespace twintag::mapping
