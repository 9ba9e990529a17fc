#pragma once
// What the map builder gives: the trajectory, the scans, the loop closures,
// the pieces of the recording and the summary of the run.

#include <string>
#include <vector>

#include "twintag/common/trajectory.h"
#include "twintag/mapping/odometry_scale.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {

struct LoopClosure {
  int node = 0;
  int anchor_node = 0;  // The submap's first node.
  double score = 0.0;
  bool rejected = false;  // Dropped after optimisation.
  bool injected = false;  // Offered by a study's injector (mapping/studies), not found by the matcher.
};

struct MapBuildSummary {
  int nodes = 0;  // Every scan of the dataset, in the map or not.
  int submaps = 0;
  double submap_memory_mb = 0.0;  // Every submap's grid at the end.
  int local_matches_ok = 0;
  int local_matches_rescued = 0;   // Of those, found only by the wide search.
  int local_matches_held = 0;      // Of those, held at the prediction along a direction the scan did not fix.
  int local_matches_fallback = 0;  // Degenerate or failed: odometry used.
  double odometry_scale = 1.0;     // Learnt at the end (OdometryScaleOptions)...
  double odometry_scale_travel_m = 0.0;  // ...over this much travel the scans fixed...
  OdometryNoise odometry_noise;          // ...and the noise about it (unknown on too few segments).
  int suspect_scans = 0;                 // Of those, scans that did not fit the submaps (not inserted).
  int breaks = 0;                        // Breaks in the recording: pieces - 1.
  std::vector<double> gap_restarts_t;  // Gaps the odometry crossed, where the submaps restarted (scan times).
  int join_searches = 0;               // Whole-submap searches for pieces not yet joined.
  int pieces_apart = 0;                // Pieces left out of the map.
  int loop_searches = 0;
  int loops_found = 0;
  int loops_rejected = 0;
  int loops_ambiguous = 0;    // Matches that fit two places of their submap equally well (not added).
  int injected = 0;           // Closures a study's injector added...
  int injected_rejected = 0;  // ...and how many of them the back end dropped.
  int optimizations = 0;
  double seconds = 0.0;
  double scans_per_second = 0.0;
};

// A stretch of the recording between breaks, and how it came into the map.
struct TrajectoryPiece {
  enum class Status {
    kMap,     // The first piece of the map.
    kJoined,  // Joined to it by matching its scans against the map's submaps.
    kApart,   // Not joined (no match, or an ambiguous one): not in the map.
  };
  int first_scan = 0, last_scan = 0;  // Dataset scan indices, inclusive.
  Status status = Status::kMap;
  // kJoined (or kApart, joined to other pieces kept apart): the scan whose
  // match confirmed the join.
  int joined_at_scan = -1;
  double join_score = 0.0;
  std::string why;                     // kApart: why it was kept apart.
  std::vector<TimedPose2> trajectory;  // kApart: its poses in a frame of its own.
};

struct MapBuildResult {
  // The map's scans only (without the pieces kept apart); the loop closures'
  // node indices index these.
  std::vector<TimedPose2> trajectory;  // map_from_base per scan, at the scan's timestamp.
  std::vector<FilteredScan> scans;     // In base_link, for building the final map.
  std::vector<int> piece_of_scan;      // Index into pieces, per trajectory entry.
  std::vector<LoopClosure> loop_closures;
  std::vector<TrajectoryPiece> pieces;  // One when the recording has no break.
  MapBuildSummary summary;
};

}  // namespace twintag::mapping
