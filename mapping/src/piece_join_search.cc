#include "piece_join_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "twintag/common/angles.h"
#include "twintag/mapping/ray_contradiction.h"

namespace twintag::mapping {

std::string PieceJoinOptions::Check() const {
  if (every_n_nodes < 1) return "join.every_n_nodes must be >= 1";
  if (max_every_n_nodes < every_n_nodes) return "join.max_every_n_nodes must be >= every_n_nodes";
  if (max_submaps_per_search < 1) return "join.max_submaps_per_search must be >= 1";
  if (max_search_points < 10) return "join.max_search_points must be >= 10";
  if (!(min_score > 0.0 && min_score <= 1.0)) return "join.min_score must be in (0, 1]";
  if (!(ambiguity_ratio > 0.0 && ambiguity_ratio <= 1.0)) return "join.ambiguity_ratio must be in (0, 1]";
  if (!(separation_m > 0.0) || !(separation_rad > 0.0)) return "join.separation must be > 0";
  if (confirmations < 1) return "join.confirmations must be >= 1";
  if (!(agree_translation_m > 0.0) || !(agree_rotation_rad > 0.0)) return "join.agree tolerances must be > 0";
  if (!(max_contradicted >= 0.0 && max_contradicted <= 1.0)) return "join.max_contradicted must be in [0, 1]";
  if (!(contradicted_ratio > 0.0)) return "join.contradicted_ratio must be > 0";
  if (!(contradicted_floor >= 0.0 && contradicted_floor <= max_contradicted))
    return "join.contradicted_floor must be in [0, max_contradicted]";
  if (const std::string why = contradiction.Check(); !why.empty()) return "join." + why;
  return "";
}

PieceJoinSearch::PieceJoinSearch(const MapBuilderOptions& options, MatcherCache* cache)
    : options_(options), cache_(*cache), near_(options.loop_search) {
  near_.linear_window_m =
      std::max(options.local_search.linear_window_m, options.breaks.rescue_linear_window_m);
  near_.angular_window_rad =
      std::max(options.local_search.angular_window_rad, options.breaks.rescue_angular_window_rad);
  near_.min_score = options.local_search.min_score;
}

void PieceJoinSearch::StartPiece() {
  evidence_.clear();
  searched_ = 0;
  contradicted_ = 0;
  next_node_ = 0;
  interval_ = options_.join.every_n_nodes;
}

bool PieceJoinSearch::Agree(const Hypothesis& a, const Hypothesis& b, const Pose2& at) const {
  const Pose2 pa = a.correction * at, pb = b.correction * at;
  return a.part == b.part && std::hypot(pa.x - pb.x, pa.y - pb.y) <= options_.join.agree_translation_m &&
         std::abs(NormalizeAngle(pa.yaw - pb.yaw)) <= options_.join.agree_rotation_rad;
}

bool PieceJoinSearch::Verify(const FilteredScan& scan, const LocalSlam& local,
                             const std::vector<Pose2>& global, const std::vector<int>& part, int node,
                             const FastMatcherOptions* near, Hypothesis* h) {
  const auto& submaps = local.submaps();
  const Pose2 map_from_base = h->correction * global[node];
  const double resolution = options_.grid.resolution_m;
  h->score = 0.0;
  const Submap* best = nullptr;
  Pose2 best_grid_from_base;
  for (size_t index = 0; index < submaps.size(); ++index) {
    const Submap* submap = submaps[index].get();
    if (!submap->grid.finished() || part[submap->piece] != h->part) continue;
    const Pose2 map_from_grid = MapFromGrid(*submap, local, global);
    Pose2 grid_from_base = map_from_grid.inverse() * map_from_base;
    // Only submaps that saw the ground the robot would stand on.
    const Eigen::Vector2d cell = grid_from_base.translation() / resolution;
    if ((cell.array() < submap->grid.min_cell().cast<double>().array()).any() ||
        (cell.array() > submap->grid.max_cell().cast<double>().array()).any())
      continue;
    if (near) {
      const MatchResult coarse =
          cache_.Get(static_cast<int>(index), submap->grid).Match(scan.hits_in_base, grid_from_base, *near);
      if (coarse.status != MatchStatus::kOk) continue;
      grid_from_base = coarse.map_from_base;
    } else if (ScoreMatch(submap->grid, scan.hits_in_base, grid_from_base) < 0.5 * options_.join.min_score) {
      continue;
    }
    const MatchResult refined =
        RefineMatch(submap->grid, scan.hits_in_base, grid_from_base, grid_from_base, options_.refine);
    if (refined.status != MatchStatus::kOk || refined.score <= h->score) continue;
    h->score = refined.score;
    best = submap;
    best_grid_from_base = refined.map_from_base;
    h->closure = ClosureOnSubmap(*submap, node, refined, local, options_);
    // The hypothesis as refined on its best submap.
    h->correction = map_from_grid * refined.map_from_base * global[node].inverse();
  }
  if (h->score < options_.join.min_score) return false;
  const double bar = ContradictionBar(local);
  if (FractionContradicted(best->grid, scan, local.laser_in_base(), best_grid_from_base,
                           options_.join.contradiction) > bar) {
    ++contradicted_;
    last_bar_ = bar;
    return false;
  }
  return true;
}

double PieceJoinSearch::ContradictionBar(const LocalSlam& local) const {
  const PieceJoinOptions& o = options_.join;
  const double typical = local.TypicalContradiction();
  if (typical < 0.0) return o.max_contradicted;  // No yardstick yet.
  return std::min(o.max_contradicted, std::max(o.contradicted_floor, o.contradicted_ratio * typical));
}

PieceJoin PieceJoinSearch::Search(int node, const FilteredScan& scan, const LocalSlam& local,
                                  const PoseGraphBackend& backend, int* searches) {
  PieceJoin out;
  const PieceJoinOptions& o = options_.join;
  if (interval_ == 0) interval_ = o.every_n_nodes;
  if (node < next_node_ || static_cast<int>(scan.hits_in_base.size()) < options_.loop_search.min_points)
    return out;
  const std::vector<int> part = backend.PartOfPiece();
  const int own = part[local.piece()];
  std::vector<size_t> eligible;
  const auto& submaps = local.submaps();
  for (size_t s = 0; s < submaps.size(); ++s) {
    if (submaps[s]->grid.finished() && part[submaps[s]->piece] != own) eligible.push_back(s);
  }
  if (eligible.empty()) return out;
  next_node_ = node + interval_;
  interval_ = std::min(2 * interval_, o.max_every_n_nodes);
  const std::vector<Pose2>& global = backend.global();
  const double resolution = options_.grid.resolution_m;

  // Hypotheses: each searched submap's best place and its best other place.
  std::vector<Hypothesis> hypotheses;
  auto add = [&](int target_part, const Pose2& map_from_grid, const Pose2& grid_from_base) {
    Hypothesis h;
    h.part = target_part;
    h.correction = map_from_grid * grid_from_base * global[node].inverse();
    for (const Hypothesis& other : hypotheses) {
      if (Agree(other, h, global[node])) return;
    }
    hypotheses.push_back(h);
  };
  // Every k-th point: the whole-submap search costs as its points; the
  // verification below uses them all.
  std::vector<Eigen::Vector2f> points;
  const size_t stride = (scan.hits_in_base.size() + o.max_search_points - 1) / o.max_search_points;
  for (size_t k = 0; k < scan.hits_in_base.size(); k += stride) points.push_back(scan.hits_in_base[k]);
  const int take = std::min<int>(o.max_submaps_per_search, static_cast<int>(eligible.size()));
  for (int k = 0; k < take; ++k) {
    const size_t index = eligible[cursor_++ % eligible.size()];
    const Submap& submap = *submaps[index];
    const ProbabilityGrid& grid = submap.grid;
    // The whole submap at every rotation: the window centred on its known cells.
    const Eigen::Vector2d lo = grid.min_cell().cast<double>() * resolution;
    const Eigen::Vector2d hi = (grid.max_cell().cast<double>() + Eigen::Vector2d::Ones()) * resolution;
    FastMatcherOptions whole = options_.loop_search;
    whole.linear_window_m = 0.5 * (hi - lo).maxCoeff();
    whole.angular_window_rad = kPi;
    whole.min_score = 0.5 * o.min_score;  // Verified below against the whole part.
    const Eigen::Vector2d center = 0.5 * (lo + hi);
    ++*searches;
    ++searched_;
    const RunnerUpMatch match = cache_.Get(static_cast<int>(index), grid)
                                    .MatchWithRunnerUp(points, Pose2(center.x(), center.y(), 0.0), whole,
                                                       o.separation_m, o.separation_rad);
    if (match.best.status != MatchStatus::kOk) continue;
    const Pose2 map_from_grid = MapFromGrid(submap, local, global);
    add(part[submap.piece], map_from_grid, match.best.map_from_base);
    if (match.has_runner_up) add(part[submap.piece], map_from_grid, match.runner_up_grid_from_base);
  }
  std::vector<Hypothesis> verified;
  for (Hypothesis& h : hypotheses) {
    if (Verify(scan, local, global, part, node, nullptr, &h)) verified.push_back(h);
  }
  // No break after all (an occlusion, stale odometry that lasted): the
  // piece's frame as the odometry carried it, searched near.
  Hypothesis carried;
  carried.part = part[local.piece() - 1];
  if (carried.part != own && Verify(scan, local, global, part, node, &near_, &carried)) {
    bool known = false;
    for (const Hypothesis& h : verified) known = known || Agree(h, carried, global[node]);
    if (!known) verified.push_back(carried);
  }
  return Decide(node, std::move(verified), global);
}

PieceJoin PieceJoinSearch::Decide(int node, std::vector<Hypothesis> verified,
                                  const std::vector<Pose2>& global) {
  PieceJoin out;
  const PieceJoinOptions& o = options_.join;
  if (verified.empty()) return out;
  std::sort(verified.begin(), verified.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  Evidence e;
  e.node = node;
  e.best = verified.front();
  for (size_t k = 1; k < verified.size(); ++k) {
    if (Agree(verified[k], e.best, global[node])) continue;  // Refined onto the same place.
    e.second_score = verified[k].score;
    break;
  }
  e.ambiguous = e.second_score >= o.ambiguity_ratio * e.best.score;
  evidence_.push_back(e);
  if (e.ambiguous) return out;

  // This scan, confirmed by earlier unambiguous ones that agree with it, and
  // contradicted by none.
  std::vector<const Evidence*> agreeing;
  for (const Evidence& earlier : evidence_) {
    if (earlier.ambiguous) continue;
    if (!Agree(earlier.best, e.best, global[node])) return out;
    agreeing.push_back(&earlier);
  }
  if (static_cast<int>(agreeing.size()) < o.confirmations) return out;
  out.joined = true;
  out.correction = e.best.correction;
  out.score = e.best.score;
  for (const Evidence* a : agreeing) out.closures.push_back(a->best.closure);
  return out;
}

std::string PieceJoinSearch::WhyApart() const {
  char text[240];
  int unambiguous = 0, ambiguous = 0;
  double best = 0.0, ambiguous_best = 0.0, ambiguous_second = 0.0;
  for (const Evidence& e : evidence_) {
    if (e.ambiguous) {
      ++ambiguous;
      if (e.best.score > ambiguous_best) {
        ambiguous_best = e.best.score;
        ambiguous_second = e.second_score;
      }
    } else {
      ++unambiguous;
      best = std::max(best, e.best.score);
    }
  }
  if (evidence_.empty()) {
    std::snprintf(text, sizeof(text), "none of its scans matched the map (%d whole-submap searches)",
                  searched_);
  } else if (ambiguous > 0) {
    std::snprintf(text, sizeof(text),
                  "ambiguous: %d of its %d matched scans fit two places of the map as well (best %.2f, other "
                  "place %.2f)",
                  ambiguous, ambiguous + unambiguous, ambiguous_best, ambiguous_second);
  } else {
    std::snprintf(text, sizeof(text),
                  "%d of its scans matched (best %.2f), not enough agreeing ones to confirm a join",
                  unambiguous, best);
  }
  std::string why = text;
  if (contradicted_ > 0)
    why += "; " + std::to_string(contradicted_) +
           " places that fit were refused: the scans' rays contradicted what the map saw there (more than " +
           std::to_string(static_cast<int>(std::lround(100.0 * last_bar_))) + "%)";
  return why;
}

}  // namespace twintag::mapping
