#pragma once
// The map builder's options, one struct per stage, each with its Check();
// the map builder's internals take them from here.

#include <string>

#include "twintag/mapping/fast_correlative_matcher.h"
#include "twintag/mapping/odometry_scale.h"
#include "twintag/mapping/pose_graph.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/ray_contradiction.h"
#include "twintag/mapping/scan_matching.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {

// A break in the recording (a kidnap, a robot pushed while its odometry was
// off): scans that fit the local submaps far worse than the scans before
// them, even searched wide, several in a row. The scans after it start a new
// piece of trajectory.
struct RecordingBreakOptions {
  bool enabled = true;
  double score_ratio = 0.6;  // Suspect: match score below this fraction of the recent median...
  int history_scans = 20;    // ...of this many matched scans (at least half of them seen).
  // A suspect scan is searched again this wide around the odometry (stale
  // odometry, a fast turn); a fit there is a match, not a break.
  double rescue_linear_window_m = 0.6;
  double rescue_angular_window_rad = 0.5;
  double rescue_min_gain = 0.05;  // The wide search's place must beat the small window's by this.
  // A break: at least confirm_scans suspect scans in a row, lasting while
  // the odometry drove confirm_travel_m or turned confirm_turn_rad, or for
  // confirm_seconds: a person in front of the laser, a door, stale odometry
  // pass; a robot elsewhere goes on not fitting.
  int confirm_scans = 5;
  double confirm_travel_m = 1.0;
  double confirm_turn_rad = 1.0;
  double confirm_seconds = 10.0;
  // A gap in the recording that the odometry crossed: scans this far apart,
  // and the odometry over the gap (and the scan after it: a log whose scans
  // carry the odometry last received has it one scan late) moved at least
  // gap_min_travel_m or turned gap_min_turn_rad. A run of misfits that starts
  // there is the unseen motion's (a turn into ground the submaps have not
  // seen, the odometry's error over seconds), not a kidnap: the submaps
  // restart at the odometry's pose, in the same piece. A gap the odometry
  // says nothing of (a robot carried while recording paused) still breaks.
  double gap_seconds = 1.0;
  double gap_min_travel_m = 0.2;
  double gap_min_turn_rad = 0.3;

  std::string Check() const;
};

// Joining a piece of trajectory to the others (piece_join_search.h): its
// scans searched over the whole of finished submaps of the pieces it is not
// joined to, at every rotation; a join needs agreeing matches that no other
// place fits as well.
struct PieceJoinOptions {
  int every_n_nodes = 10;            // Searches while the piece is not joined, the interval...
  int max_every_n_nodes = 80;        // ...doubled after each search that does not join, up to this.
  int max_submaps_per_search = 6;    // Taken in turn from the candidates.
  int max_search_points = 200;       // The scan thinned to this for the whole-submap search.
  double min_score = 0.6;            // Mean probability at the points.
  double ambiguity_ratio = 0.9;      // A second place scoring this fraction of the best: ambiguous.
  double separation_m = 1.0;         // "Another place": this far in translation...
  double separation_rad = 0.5;       // ...or in rotation.
  int confirmations = 2;             // Agreeing unambiguous matches (from different scans) that join.
  double agree_translation_m = 0.3;  // Agreement of two joins, at the scan's pose.
  double agree_rotation_rad = 0.05;
  // A place where more than max_contradicted of the scan's rays contradict
  // the submap (through a wall it is sure of, or returning from its free
  // space) is not the scan's; nor one contradicted more than
  // contradicted_ratio times as much as the recording's scans contradict
  // their own submaps (the median), with contradicted_floor as the least bar:
  // a simulated laser contradicts a right place by ~1%, a look-alike by
  // 14-31%; a real one its own submaps by 3-4% (median).
  double max_contradicted = 0.3;
  double contradicted_ratio = 4.0;
  double contradicted_floor = 0.05;
  RayContradictionOptions contradiction;

  std::string Check() const;
};

// Submaps: how many insertions make one, and the motion filter for inserting.
struct SubmapOptions {
  int scans_per_submap = 60;            // Insertions before a submap is finished.
  double insert_min_distance_m = 0.05;  // Motion filter for submap insertion.
  double insert_min_angle_rad = 0.02;

  std::string Check() const;
};

// The front end's search around the odometry's prediction, beyond the
// matcher's own window. The odometry's rotation is trusted less the more it
// says the robot turned since the last scan (its lag behind the laser, wheel
// slip): the angular window grows by angular_window_per_rad per radian (up
// to max_angular_window_rad), and the refinement's rotation prior is divided
// by 1 + turn / prior_turn_scale_rad.
struct LocalMatchOptions {
  double angular_window_per_rad = 0.6;
  double max_angular_window_rad = 0.8;
  double prior_turn_scale_rad = 0.05;

  std::string Check(const CorrelativeMatcherOptions& local_search) const;
};

// Loop closures: which finished submaps a node is searched against, the
// window, the closure's sigmas and when the optimised graph drops one.
struct LoopClosureOptions {
  int every_n_nodes = 5;
  double max_distance_m = 12.0;  // Node estimate to submap centre.
  int min_node_gap = 100;        // Only submaps finished this many nodes ago.
  int max_submaps_per_node = 6;  // Nearest candidates searched per node.
  // A closure's match is as precise as the front end's (its grid holds the
  // same scans): half the sigmas it had, and closures the optimised graph
  // puts 3 of them off dropped (7.5 cm, was 6 x 0.05 = 30 cm): Intel 0.0154
  // -> 0.0149 m, ACES and CSAIL unchanged (docs/mapping.md).
  double sigma_translation_m = 0.025;
  double sigma_rotation_rad = 0.005;
  // A closure's translation sigma along the direction its match constrains
  // least: sigma_translation / sqrt(the match's information ratio), at most
  // this many times sigma_translation (a corridor's axis cannot pull the
  // graph as its walls do). 1: isotropic.
  double max_weak_sigma_factor = 10.0;
  double reject_sigmas = 3.0;  // Drop closures the optimised graph puts this far off.
  // The search's window around a node's estimate: base + per metre the graph
  // travels between the node and the submap (so as far as that estimate can
  // have drifted), at most loop_search.linear_window. A turn counts
  // travel_per_rad metres per radian.
  double window_base_m = 1.0;
  double window_per_m = 0.05;
  double travel_per_rad = 1.0;
  // A scan that did not fix its motion (odometry only, or a corridor's axis
  // held at the prediction) drifts at the odometry's rate: its travel counts
  // this many times.
  double travel_unconstrained_factor = 5.0;
  // A match with a runner-up (a place this far from it) scoring this much of
  // it fits two places: not a closure (> 1: never).
  double ambiguity_ratio = 0.9;
  double ambiguity_separation_m = 1.0;
  double ambiguity_separation_rad = 0.5;
  int matcher_cache_size = 48;  // Submap branch-and-bound stacks kept in memory.

  std::string Check() const;
};

// Sequential edges: sigma = base + per metre (or radian) of motion.
struct SequentialEdgeOptions {
  double sigma_translation_m = 0.01;
  double sigma_translation_per_m = 0.02;
  double sigma_rotation_rad = 0.002;
  double sigma_rotation_per_rad = 0.02;

  std::string Check() const;
};

struct MapBuilderOptions {
  ScanFilterOptions filter;
  ProbabilityGridOptions grid;
  CorrelativeMatcherOptions local_search;  // Small window around the odometry prediction.
  LocalMatchOptions local;
  CeresMatcherOptions refine;
  SubmapOptions submaps;
  FastMatcherOptions loop_search;
  LoopClosureOptions loop;
  PoseGraphOptions pose_graph;
  SequentialEdgeOptions sequential;
  int optimize_every_n_nodes = 150;
  RecordingBreakOptions breaks;
  PieceJoinOptions join;
  OdometryScaleOptions odometry_scale;
  // Scale each prediction by it as well. Off: on the Freiburg logs the maps
  // then drift within the usual spread but ACES's is one the localizer gets
  // lost on once (docs/mapping.md); the scale is learnt and written anyway.
  bool apply_odometry_scale = false;

  std::string Check() const;
};

// Reads overrides from a YAML file (keys as in docs/mapping.md); unknown keys
// are errors. Starts from the defaults.
MapBuilderOptions ReadMapBuilderOptions(const std::string& path);

}  // namespace twintag::mapping
