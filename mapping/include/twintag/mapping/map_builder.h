#pragma once
// The commissioning map builder: 2D graph SLAM over a dataset's scans.
// Front end: each scan is matched (correlative search, then Ceres) against
// the older of two overlapping active submaps, with the odometry as prior and
// as fallback. Back end: finished submaps are searched for loop closures by
// branch and bound around the current estimate; accepted closures join a
// Ceres pose graph over all scan nodes with a robust loss, and closures the
// optimised graph disagrees with are dropped.

#include <functional>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/mapping/fast_correlative_matcher.h"
#include "twintag/mapping/pose_graph.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/scan_matching.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {

struct MapBuilderOptions {
  ScanFilterOptions filter;
  ProbabilityGridOptions grid;
  CorrelativeMatcherOptions local_search;  // Small window around the odometry prediction.
  CeresMatcherOptions refine;
  FastMatcherOptions loop_search;
  PoseGraphOptions pose_graph;

  int scans_per_submap = 60;            // Insertions before a submap is finished.
  double insert_min_distance_m = 0.05;  // Motion filter for submap insertion.
  double insert_min_angle_rad = 0.02;
  int loop_closure_every_n_nodes = 5;
  double loop_max_distance_m = 12.0;  // Node estimate to submap centre.
  int loop_min_node_gap = 100;        // Only submaps finished this many nodes ago.
  int loop_max_submaps_per_node = 6;  // Nearest candidates searched per node.
  int optimize_every_n_nodes = 150;
  // Sequential edges: sigma = base + per metre (or radian) of motion.
  double sequential_sigma_translation_m = 0.01;
  double sequential_sigma_translation_per_m = 0.02;
  double sequential_sigma_rotation_rad = 0.002;
  double sequential_sigma_rotation_per_rad = 0.02;
  double loop_sigma_translation_m = 0.05;
  double loop_sigma_rotation_rad = 0.01;
  double loop_reject_sigmas = 6.0;  // Drop closures the optimised graph puts this far off.
  int matcher_cache_size = 48;      // Submap branch-and-bound stacks kept in memory.

  std::string Check() const;
};

// Reads overrides from a YAML file (keys as in docs/mapping.md); unknown keys
// are errors. Starts from the defaults.
MapBuilderOptions ReadMapBuilderOptions(const std::string& path);

struct LoopClosure {
  int node = 0;
  int anchor_node = 0;  // The submap's first node.
  double score = 0.0;
  bool rejected = false;  // Dropped after optimisation.
  bool injected = false;  // Offered by a ConstraintInjector, not found by the matcher.
};

struct MapBuildSummary {
  int nodes = 0;
  int submaps = 0;
  double submap_memory_mb = 0.0;  // Every submap's grid at the end.
  int local_matches_ok = 0;
  int local_matches_fallback = 0;  // Degenerate or failed: odometry used.
  int loop_searches = 0;
  int loops_found = 0;
  int loops_rejected = 0;
  int injected = 0;           // Closures a ConstraintInjector added...
  int injected_rejected = 0;  // ...and how many of them the back end dropped.
  int optimizations = 0;
  double seconds = 0.0;
  double scans_per_second = 0.0;
};

struct MapBuildResult {
  std::vector<TimedPose2> trajectory;  // map_from_base per scan, at the scan's timestamp.
  std::vector<FilteredScan> scans;     // In base_link, for building the final map.
  std::vector<LoopClosure> loop_closures;
  MapBuildSummary summary;
};

// Loop closures from outside the matcher, offered at every node after its
// loop search and treated like found ones. Robustness studies add confident
// wrong closures through it (bench/src/wrong_closures.h); the map builder
// itself never injects anything.
class ConstraintInjector {
 public:
  virtual ~ConstraintInjector() = default;
  // global: the current estimate of nodes 0..node (of `nodes` in all).
  virtual std::vector<PoseGraphEdge> At(int node, int nodes, const std::vector<Pose2>& global) = 0;
};

// Throws InputError for datasets it cannot map (no scans, no valid ranges).
MapBuildResult BuildMap(const Dataset& dataset, const MapBuilderOptions& options,
                        const std::function<void(long done, long total)>& progress = {},
                        ConstraintInjector* injector = nullptr);

}  // namespace twintag::mapping
