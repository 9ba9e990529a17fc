#pragma once
// The map builder's front end: each scan predicted by odometry and matched
// (correlative search, then Ceres) against the older of two overlapping
// active submaps; inserted into both when the robot has moved. It also
// watches for breaks in the recording (recording_breaks.h): a scan that does
// not fit is not inserted, and a run of them starts a new piece of trajectory
// with submaps of its own (after a gap the odometry crossed, only new submaps).

#include <array>
#include <deque>
#include <memory>
#include <vector>

#include "recording_breaks.h"
#include "twintag/mapping/map_build_result.h"
#include "twintag/mapping/map_builder_options.h"
#include "twintag/mapping/odometry_scale.h"

namespace twintag::mapping {

struct Submap {
  ProbabilityGrid grid;
  int anchor_node = 0;  // The grid lives in the local frame; this node anchors it in the graph.
  int last_node = 0;
  int piece = 0;  // The piece of trajectory whose scans built it.
  int insertions = 0;
  Eigen::Vector2d center_in_local = Eigen::Vector2d::Zero();
  explicit Submap(const ProbabilityGridOptions& options) : grid(options) {}
};

struct LocalNode {
  Pose2 local_from_base;
  bool matched = false;       // False: the odometry prediction (no submap yet, or the match failed).
  bool rescued = false;       // Matched by the wide search only.
  bool suspect = false;       // Did not fit the submaps (the odometry prediction, not inserted).
  bool degenerate = false;    // Matched, but a direction (a corridor's axis) held at the prediction.
  double score = 0.0;         // The accepted match's mean probability (0 when unmatched).
  int break_first_node = -1;  // >= 0: a break confirmed at this scan; the new piece starts there.
  bool gap_restart = false;   // A run of misfits after a gap the odometry crossed: new submaps, same piece.
};

// The median of fractions in [0, 1] to 0.001, in constant memory.
class FractionMedian {
 public:
  void Add(double fraction);
  double Median() const;  // -1 when empty.

 private:
  std::array<long, 1001> bins_{};
  long count_ = 0;
};

class LocalSlam {
 public:
  LocalSlam(const MapBuilderOptions& options, const LaserSpec& laser);

  // Node `node`; odom_delta is the odometry from the previous node's scan.
  LocalNode AddScan(int node, const FilteredScan& scan, const Pose2& odom_delta);

  const std::vector<std::unique_ptr<Submap>>& submaps() const { return submaps_; }
  const Pose2& local_from_base(int node) const { return local_[node]; }
  int piece() const { return piece_; }
  const Eigen::Vector2f& laser_in_base() const { return laser_in_base_; }
  const OdometryScale& odometry_scale() const { return odometry_scale_; }
  // The median fraction of rays that contradict their own submap
  // (ray_contradiction.h) over a sample of the recording's accepted matches,
  // every piece; -1 before the first. How much this laser in this world
  // contradicts a right place: the yardstick for a join's.
  double TypicalContradiction() const { return typical_contradiction_.Median(); }
  // The scans since the last that fitted, if they may be a break (not the
  // misfits after a gap the odometry crossed): the recording's end can cut a
  // break short of its confirmation.
  int UnconfirmedBreakRun() const { return breaks_.RunFollowsCrossedGap() ? 0 : breaks_.SuspectRun(); }

 private:
  MatchResult MatchAgainst(const ProbabilityGrid& grid, const FilteredScan& scan, const Pose2& predicted,
                           const CorrelativeMatcherOptions& window) const;
  // The coarse result refined (held near `prior`), below min_score a low score.
  MatchResult Refine(const ProbabilityGrid& grid, const FilteredScan& scan, const MatchResult& coarse,
                     const Pose2& prior, double min_score) const;
  // The wide search by branch and bound: its stack is built once a run of
  // suspect scans (nothing is inserted meanwhile).
  MatchResult Rescue(const ProbabilityGrid& grid, const FilteredScan& scan, const Pose2& predicted);
  // Fresh submaps from the next insertion on (a gap the odometry crossed);
  // StartPiece also starts a new piece of trajectory (a break).
  void FinishActiveSubmaps();
  void StartPiece();
  void Insert(int node, const FilteredScan& scan);

  const MapBuilderOptions& options_;
  FastMatcherOptions rescue_search_;
  std::unique_ptr<FastCorrelativeMatcher> rescue_matcher_;  // For the front submap as it is now.
  Eigen::Vector2f laser_in_base_;
  std::vector<Pose2> local_;
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::deque<int> active_;  // Up to two overlapping submaps; front is the older.
  Pose2 last_inserted_;
  bool inserted_any_ = false;
  int piece_ = 0;
  BreakDetector breaks_;
  // The last scan the small window matched, and the odometry since: stale
  // odometry holds still while the wide search follows the robot, then
  // catches up in one jump that chaining from the followed poses would count
  // twice.
  int anchor_node_ = -1;
  Pose2 odometry_since_anchor_;
  CeresMatcherOptions refine_;  // This scan's refinement: its rotation prior eased by the odometry's turn.
  OdometryScale odometry_scale_;
  FractionMedian typical_contradiction_;
  int accepted_ = 0;
};

}  // namespace twintag::mapping
