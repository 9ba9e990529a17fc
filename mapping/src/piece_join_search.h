#pragma once
// Joining the current piece of a recording (the scans after a break) to the
// rest of the map. No estimate relates the two frames, so a scan is searched
// over the whole of a few finished submaps of the other parts of the graph,
// at every rotation, by branch and bound; each submap's best place and its
// best other place are hypotheses for where the piece's frame lies, and so is
// the frame the odometry carried across the break (no break after all). A submap
// is a local view (it favours places near where it was built), so every
// hypothesis is then scored against every submap of its part, and the best
// two distinct ones compared: a second place fitting as well (a symmetric
// hall, a repeated aisle) makes the scan ambiguous. A join needs
// unambiguous scans that agree and none that disagree; otherwise the piece
// is kept apart, and why is said.

#include <string>
#include <vector>

#include "loop_closure_search.h"
#include "pose_graph_backend.h"

namespace twintag::mapping {

struct PieceJoin {
  bool joined = false;
  Pose2 correction;  // Moves the piece's part of the graph into the target's frame.
  std::vector<FoundClosure> closures;
  double score = 0.0;
};

class PieceJoinSearch {
 public:
  PieceJoinSearch(const MapBuilderOptions& options, MatcherCache* cache);

  // Searches for `node` of the current piece (when due); a join when its
  // scan confirms earlier ones.
  PieceJoin Search(int node, const FilteredScan& scan, const LocalSlam& local,
                   const PoseGraphBackend& backend, int* searches);
  // A new piece: the evidence so far was about the previous one.
  void StartPiece();
  // Why the current piece is not joined, from the evidence gathered.
  std::string WhyApart() const;

 private:
  // Where the piece's frame lies in another part's: one scan's answer.
  struct Hypothesis {
    int part = 0;
    Pose2 correction;  // Target part's frame from the piece's frame.
    double score = 0.0;
    FoundClosure closure;  // The best submap's match.
  };
  struct Evidence {
    int node = 0;
    Hypothesis best;
    double second_score = 0.0;  // The best distinct other place (0: none).
    bool ambiguous = false;
  };
  bool Agree(const Hypothesis& a, const Hypothesis& b, const Pose2& at) const;
  // The hypothesis scored on every finished submap of its part that saw the
  // ground there (searched first in the window `near`, if given), and moved
  // onto its best fit; false if none fits at the minimum score.
  // The most of a scan's rays a join's place may contradict (PieceJoinOptions).
  double ContradictionBar(const LocalSlam& local) const;
  bool Verify(const FilteredScan& scan, const LocalSlam& local, const std::vector<Pose2>& global,
              const std::vector<int>& part, int node, const FastMatcherOptions* near, Hypothesis* h);
  // The scan's verified places as evidence: a join once enough unambiguous
  // scans agree on one place and none contradicts it.
  PieceJoin Decide(int node, std::vector<Hypothesis> verified, const std::vector<Pose2>& global);

  const MapBuilderOptions& options_;
  MatcherCache& cache_;
  FastMatcherOptions near_;  // The carried frame's search: the front end's rescue window.
  std::vector<Evidence> evidence_;
  size_t cursor_ = 0;  // Round robin over the candidate submaps.
  int next_node_ = 0;  // The next scan due a search...
  int interval_ = 0;   // ...and the interval, doubled after each search that does not join.
  int searched_ = 0;
  int contradicted_ = 0;   // Places that fit but the scan's rays contradicted...
  double last_bar_ = 0.0;  // ...more than this fraction (the last refusal's).
};

}  // namespace twintag::mapping
