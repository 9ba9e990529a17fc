#include "twintag/mapping/map_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "constraint_injector.h"
#include "local_slam.h"
#include "loop_closure_search.h"
#include "piece_join_search.h"
#include "pose_graph_backend.h"
#include "twintag/common/angles.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {

std::string MapBuilderOptions::Check() const {
  for (const std::string& why :
       {filter.Check(), grid.Check(), local_search.Check(), refine.Check(), loop_search.Check(),
        pose_graph.Check(), breaks.Check(), join.Check(), odometry_scale.Check()}) {
    if (!why.empty()) return why;
  }
  for (const std::string& why :
       {submaps.Check(), local.Check(local_search), loop.Check(), sequential.Check()}) {
    if (!why.empty()) return why;
  }
  if (optimize_every_n_nodes < 1) return "optimize_every_n_nodes must be >= 1";
  return "";
}

std::string SubmapOptions::Check() const {
  if (scans_per_submap < 2) return "scans_per_submap must be >= 2";
  if (!(insert_min_distance_m >= 0.0) || !(insert_min_angle_rad >= 0.0)) return "motion filter must be >= 0";
  return "";
}

std::string LocalMatchOptions::Check(const CorrelativeMatcherOptions& local_search) const {
  if (!(angular_window_per_rad >= 0.0)) return "local_search.angular_window_per_rad must be >= 0";
  if (!(max_angular_window_rad >= local_search.angular_window_rad && max_angular_window_rad <= kPi))
    return "local_search.max_angular_window must be in [angular_window, pi]";
  if (!(prior_turn_scale_rad > 0.0)) return "local_search.prior_turn_scale must be > 0";
  return "";
}

std::string LoopClosureOptions::Check() const {
  if (every_n_nodes < 1) return "loop_closure_every_n_nodes must be >= 1";
  if (!(max_distance_m > 0.0)) return "loop_max_distance must be > 0";
  if (min_node_gap < 0) return "loop_min_node_gap must be >= 0";
  if (max_submaps_per_node < 1) return "loop_max_submaps_per_node must be >= 1";
  if (!(sigma_translation_m > 0.0) || !(sigma_rotation_rad > 0.0)) return "edge sigmas must be > 0";
  if (!(max_weak_sigma_factor >= 1.0)) return "loop_search.max_weak_sigma_factor must be >= 1";
  if (!(reject_sigmas > 0.0)) return "loop_reject_sigmas must be > 0";
  if (!(window_base_m > 0.0)) return "loop_search.window_base must be > 0";
  if (!(window_per_m >= 0.0) || !(travel_per_rad >= 0.0) || !(travel_unconstrained_factor >= 1.0))
    return "loop_search.window_per_m and travel_per_rad must be >= 0, travel_unconstrained_factor >= 1";
  if (!(ambiguity_ratio > 0.0)) return "loop_search.ambiguity_ratio must be > 0";
  if (!(ambiguity_separation_m > 0.0) || !(ambiguity_separation_rad > 0.0))
    return "loop_search.ambiguity_separation and ambiguity_separation_angle must be > 0";
  if (matcher_cache_size < 1) return "matcher_cache_size must be >= 1";
  return "";
}

std::string SequentialEdgeOptions::Check() const {
  if (!(sigma_translation_m > 0.0) || !(sigma_rotation_rad > 0.0)) return "edge sigmas must be > 0";
  if (!(sigma_translation_per_m >= 0.0) || !(sigma_rotation_per_rad >= 0.0))
    return "sequential sigmas per m / rad must be >= 0";
  return "";
}

namespace {

// Odometry pose at each scan: logged with the scan if the dataset has it,
// else interpolated from odom.csv (held at the ends).
std::vector<Pose2> OdometryAtScans(const Dataset& dataset) {
  std::vector<Pose2> out;
  out.reserve(dataset.scans.size());
  if (dataset.scan_odometry) {
    for (const OdomSample& s : *dataset.scan_odometry) out.push_back(s.odom_from_base);
    return out;
  }
  std::vector<TimedPose2> odometry;
  for (const OdomSample& s : dataset.odometry) odometry.push_back({s.t, s.odom_from_base});
  for (const Scan& scan : dataset.scans) {
    if (odometry.empty()) {
      out.emplace_back();
    } else if (scan.t <= odometry.front().t) {
      out.push_back(odometry.front().pose);
    } else if (scan.t >= odometry.back().t) {
      out.push_back(odometry.back().pose);
    } else {
      out.push_back(*InterpolatePose(odometry, scan.t));
    }
  }
  return out;
}

std::vector<FilteredScan> FilterScans(const Dataset& dataset, const ScanFilterOptions& options) {
  std::vector<FilteredScan> scans;
  scans.reserve(dataset.scans.size());
  long valid_hits = 0;
  for (const Scan& scan : dataset.scans) {
    scans.push_back(FilterScan(scan, dataset.info.laser, options));
    valid_hits += static_cast<long>(scans.back().hits_in_base.size());
  }
  if (valid_hits == 0) {
    throw InputError({dataset.PathOf("scans.csv"), 0, ""},
                     "no scan has a valid range within the filter limits");
  }
  return scans;
}

}  // namespace

namespace {

// The map is the part of the graph with the most scans (the first on a tie);
// the other parts' pieces are kept apart, with their poses in frames of
// their own.
// What the join search said of a piece: why it is not joined, or where it was.
struct PieceOutcome {
  std::string why_apart;
  int joined_at = -1;
  double join_score = 0.0;
};

void CollectResult(const Dataset& dataset, std::vector<FilteredScan>* scans, const PoseGraphBackend& backend,
                   const std::vector<PieceOutcome>& outcomes, MapBuildResult* result) {
  const int n = static_cast<int>(dataset.scans.size());
  const std::vector<int> part = backend.PartOfPiece();
  std::vector<int> scans_in_part(backend.pieces(), 0);
  for (int i = 0; i < n; ++i) ++scans_in_part[part[backend.piece_of_node(i)]];
  const int map_part =
      static_cast<int>(std::max_element(scans_in_part.begin(), scans_in_part.end()) - scans_in_part.begin());
  for (int p = 0; p < backend.pieces(); ++p) {
    TrajectoryPiece piece;
    piece.first_scan = backend.first_node_of_piece(p);
    piece.last_scan = p + 1 < backend.pieces() ? backend.first_node_of_piece(p + 1) - 1 : n - 1;
    if (part[p] != map_part) {
      piece.status = TrajectoryPiece::Status::kApart;
      std::string with;  // The other pieces of its part (1-based, as printed).
      for (int q = 0; q < backend.pieces(); ++q) {
        if (q != p && part[q] == part[p]) with += (with.empty() ? "" : ", ") + std::to_string(q + 1);
      }
      if (outcomes[p].joined_at >= 0) {
        // Its own search joined it; what it said after is of the next join.
        piece.joined_at_scan = outcomes[p].joined_at;
        piece.join_score = outcomes[p].join_score;
        char text[200];
        std::snprintf(
            text, sizeof(text),
            "joined to piece(s) %s at scan %d (score %.2f), a part of the recording the map did not "
            "join",
            with.c_str(), piece.joined_at_scan, piece.join_score);
        piece.why = text;
      } else {
        // A piece before the map's was never searched for: the map's own
        // search is why the two stayed apart.
        piece.why = p < map_part
                        ? "the map (scans from " + std::to_string(backend.first_node_of_piece(map_part)) +
                              ") did not join it: " + outcomes[map_part].why_apart
                        : outcomes[p].why_apart;
        if (!with.empty()) piece.why = "with piece(s) " + with + " joined to it; " + piece.why;
      }
      for (int i = piece.first_scan; i <= piece.last_scan; ++i)
        piece.trajectory.push_back({dataset.scans[i].t, backend.global()[i]});
    } else if (p != map_part) {
      piece.status = TrajectoryPiece::Status::kJoined;
      piece.joined_at_scan = outcomes[p].joined_at;
      piece.join_score = outcomes[p].join_score;
    }
    result->pieces.push_back(std::move(piece));
  }
  std::vector<int> index_in_map(n, -1);
  for (int i = 0; i < n; ++i) {
    if (part[backend.piece_of_node(i)] != map_part) continue;
    index_in_map[i] = static_cast<int>(result->trajectory.size());
    result->trajectory.push_back({dataset.scans[i].t, backend.global()[i]});
    result->scans.push_back(std::move((*scans)[i]));
    result->piece_of_scan.push_back(backend.piece_of_node(i));
  }
  for (LoopClosure lc : backend.loop_closures()) {
    if (index_in_map[lc.node] < 0 || index_in_map[lc.anchor_node] < 0) continue;
    lc.node = index_in_map[lc.node];
    lc.anchor_node = index_in_map[lc.anchor_node];
    result->loop_closures.push_back(lc);
  }
}

void CountLocalMatch(const LocalNode& node, MapBuildSummary* summary) {
  ++(node.matched ? summary->local_matches_ok : summary->local_matches_fallback);
  summary->local_matches_rescued += node.rescued;
  summary->local_matches_held += node.degenerate;
  summary->suspect_scans += node.suspect;
}

// A recording that ends in a run of misfits too short to confirm a break.
std::string UnconfirmedBreakWhy(const Dataset& dataset, int unconfirmed) {
  const int n = static_cast<int>(dataset.scans.size());
  char text[200];
  std::snprintf(
      text, sizeof(text),
      "the recording ended %d scans (%.1f s) into a run of scans that fit no submap: a break it did "
      "not last to confirm",
      unconfirmed, dataset.scans[n - 1].t - dataset.scans[n - unconfirmed].t);
  return text;
}

// The summary's figures the run's parts hold at the end.
void FinishSummary(const LocalSlam& local, const PoseGraphBackend& backend, int nodes,
                   MapBuildResult* result) {
  MapBuildSummary& summary = result->summary;
  for (const LoopClosure& lc : backend.loop_closures())
    summary.injected_rejected += lc.injected && lc.rejected;
  for (const TrajectoryPiece& piece : result->pieces)
    summary.pieces_apart += piece.status == TrajectoryPiece::Status::kApart;
  summary.nodes = nodes;
  summary.odometry_scale = local.odometry_scale().scale();
  summary.odometry_scale_travel_m = local.odometry_scale().calibrated_travel_m();
  summary.odometry_noise = local.odometry_scale().noise();
  summary.submaps = static_cast<int>(local.submaps().size());
  for (const auto& submap : local.submaps()) summary.submap_memory_mb += submap->grid.MemoryBytes() / 1e6;
}

}  // namespace

MapBuildResult BuildMap(const Dataset& dataset, const MapBuilderOptions& options,
                        const std::function<void(long, long)>& progress) {
  return BuildMapInjecting(dataset, options, progress, nullptr);
}

MapBuildResult BuildMapInjecting(const Dataset& dataset, const MapBuilderOptions& options,
                                 const std::function<void(long, long)>& progress,
                                 ConstraintInjector* injector) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map options"}, why);
  const auto start = std::chrono::steady_clock::now();
  if (dataset.scans.empty())
    throw InputError({dataset.directory, 0, "scans.csv"}, "the dataset has no scans");

  MapBuildResult result;
  MapBuildSummary& summary = result.summary;
  const std::vector<Pose2> odometry = OdometryAtScans(dataset);
  std::vector<FilteredScan> scans = FilterScans(dataset, options.filter);
  const int n = static_cast<int>(dataset.scans.size());
  LocalSlam local(options, dataset.info.laser);
  LoopClosureSearch search(options);
  PieceJoinSearch join_search(options, &search.cache());
  PoseGraphBackend backend(options, n);
  std::vector<PieceOutcome> outcomes(1);
  int loops_since_optimization = 0;
  for (int i = 0; i < n; ++i) {
    const FilteredScan& scan = scans[i];
    const LocalNode node = local.AddScan(i, scan, i == 0 ? Pose2() : odometry[i - 1].inverse() * odometry[i]);
    backend.AddNode(i, node.local_from_base);
    if (i > 0) {
      CountLocalMatch(node, &summary);
      backend.AddSequentialEdge(i, local.local_from_base(i - 1), node.local_from_base, node.matched,
                                node.matched && !node.degenerate);
    }
    if (node.gap_restart) summary.gap_restarts_t.push_back(scan.t);
    if (node.break_first_node >= 0) {
      outcomes.back().why_apart = join_search.WhyApart();
      backend.StartPiece(node.break_first_node);
      join_search.StartPiece();
      outcomes.emplace_back();
      ++summary.breaks;
    }
    if (i % options.loop.every_n_nodes == 0 && scan.hits_in_base.size() >= 20) {
      const std::vector<int> part = backend.PartOfPiece();
      for (const FoundClosure& f : search.Search(i, scan, local, backend, part, &summary)) {
        backend.AddLoopClosure(f.edge, f.closure, f.unapplied_travel);
        ++summary.loops_found;
        ++loops_since_optimization;
      }
    }
    if (backend.pieces() > 1 && !node.suspect) {
      const PieceJoin join = join_search.Search(i, scan, local, backend, &summary.join_searches);
      if (join.joined) {
        backend.MovePart(local.piece(), join.correction);
        for (const FoundClosure& f : join.closures) backend.AddLoopClosure(f.edge, f.closure);
        summary.loops_found += static_cast<int>(join.closures.size());
        outcomes.back().joined_at = i;
        outcomes.back().join_score = join.score;
        join_search.StartPiece();
        backend.Optimize(i, options.pose_graph.max_iterations, node.local_from_base, &summary);
        loops_since_optimization = 0;
      }
    }
    if (injector) {
      for (const PoseGraphEdge& edge : injector->At(i, n, backend.global())) {
        backend.AddLoopClosure(edge, {i, edge.from, 1.0, false, true});
        ++summary.injected;
        ++loops_since_optimization;
      }
    }
    if (loops_since_optimization > 0 && (i + 1) % options.optimize_every_n_nodes == 0) {
      backend.Optimize(i, options.pose_graph.max_iterations, node.local_from_base, &summary);
      loops_since_optimization = 0;
    }
    if (progress && (i % 100 == 0 || i + 1 == n)) progress(i + 1, n);
  }
  // A recording that ends in confirm_scans or more misfits (a kidnap at the
  // very end): their poses are the odometry's from before it, not the
  // map's. Kept apart as a piece of their own.
  const int unconfirmed = options.breaks.enabled ? local.UnconfirmedBreakRun() : 0;
  outcomes.back().why_apart = join_search.WhyApart();
  if (unconfirmed >= options.breaks.confirm_scans) {
    backend.StartPiece(n - unconfirmed);
    ++summary.breaks;
    outcomes.push_back({UnconfirmedBreakWhy(dataset, unconfirmed)});
  }
  backend.Optimize(n - 1, 4 * options.pose_graph.max_iterations, local.local_from_base(n - 1), &summary);

  CollectResult(dataset, &scans, backend, outcomes, &result);
  FinishSummary(local, backend, n, &result);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.scans_per_second = n / std::max(1e-9, summary.seconds);
  return result;
}

}  // namespace twintag::mapping
