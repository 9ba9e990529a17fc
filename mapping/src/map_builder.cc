#include "twintag/mapping/map_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <list>
#include <memory>
#include <random>
#include <unordered_map>

#include "twintag/common/errors.h"

namespace twintag::mapping {

std::string MapBuilderOptions::Check() const {
  for (const std::string& why : {filter.Check(), grid.Check(), local_search.Check(), refine.Check(),
                                 loop_search.Check(), pose_graph.Check()}) {
    if (!why.empty()) return why;
  }
  if (scans_per_submap < 2) return "scans_per_submap must be >= 2";
  if (!(insert_min_distance_m >= 0.0) || !(insert_min_angle_rad >= 0.0)) return "motion filter must be >= 0";
  if (loop_closure_every_n_nodes < 1) return "loop_closure_every_n_nodes must be >= 1";
  if (!(loop_max_distance_m > 0.0)) return "loop_max_distance must be > 0";
  if (loop_min_node_gap < 0) return "loop_min_node_gap must be >= 0";
  if (loop_max_submaps_per_node < 1) return "loop_max_submaps_per_node must be >= 1";
  if (optimize_every_n_nodes < 1) return "optimize_every_n_nodes must be >= 1";
  if (!(sequential_sigma_translation_m > 0.0) || !(sequential_sigma_rotation_rad > 0.0) ||
      !(loop_sigma_translation_m > 0.0) || !(loop_sigma_rotation_rad > 0.0)) {
    return "edge sigmas must be > 0";
  }
  if (!(loop_reject_sigmas > 0.0)) return "loop_reject_sigmas must be > 0";
  if (matcher_cache_size < 1) return "matcher_cache_size must be >= 1";
  if (wrong_closures.count < 0) return "wrong_closures.count must be >= 0";
  if (!(wrong_closures.offset_m >= 0.0)) return "wrong_closures.offset must be >= 0";
  return "";
}

namespace {

struct Submap {
  ProbabilityGrid grid;
  int anchor_node = 0;  // The grid lives in the local frame; this node anchors it in the graph.
  int last_node = 0;
  int insertions = 0;
  Eigen::Vector2d center_in_local = Eigen::Vector2d::Zero();
  explicit Submap(const ProbabilityGridOptions& options) : grid(options) {}
};

// Branch-and-bound stacks for finished submaps, least recently used dropped.
class MatcherCache {
 public:
  MatcherCache(int capacity, int depth) : capacity_(capacity), depth_(depth) {}
  const FastCorrelativeMatcher& Get(int submap, const ProbabilityGrid& grid) {
    auto it = index_.find(submap);
    if (it != index_.end()) {
      order_.splice(order_.begin(), order_, it->second);
      return *it->second->second;
    }
    order_.emplace_front(submap, std::make_unique<FastCorrelativeMatcher>(grid, depth_));
    index_[submap] = order_.begin();
    if (static_cast<int>(order_.size()) > capacity_) {
      index_.erase(order_.back().first);
      order_.pop_back();
    }
    return *order_.front().second;
  }

 private:
  using Entry = std::pair<int, std::unique_ptr<FastCorrelativeMatcher>>;
  int capacity_, depth_;
  std::list<Entry> order_;
  std::unordered_map<int, std::list<Entry>::iterator> index_;
};

std::vector<Eigen::Vector2f> Transform(const Pose2& pose, const std::vector<Eigen::Vector2f>& points) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((pose * p.cast<double>()).cast<float>());
  return out;
}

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

}  // namespace

MapBuildResult BuildMap(const Dataset& dataset, const MapBuilderOptions& options,
                        const std::function<void(long, long)>& progress) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map options"}, why);
  const auto start = std::chrono::steady_clock::now();
  if (dataset.scans.empty())
    throw InputError({dataset.directory, 0, "scans.csv"}, "the dataset has no scans");

  MapBuildResult result;
  const std::vector<Pose2> odometry = OdometryAtScans(dataset);
  result.scans.reserve(dataset.scans.size());
  long valid_hits = 0;
  for (const Scan& scan : dataset.scans) {
    result.scans.push_back(FilterScan(scan, dataset.info.laser, options.filter));
    valid_hits += static_cast<long>(result.scans.back().hits_in_base.size());
  }
  if (valid_hits == 0) {
    throw InputError({dataset.PathOf("scans.csv"), 0, ""},
                     "no scan has a valid range within the filter limits");
  }

  const int n = static_cast<int>(dataset.scans.size());
  std::vector<Pose2> local(n), global(n);
  std::vector<PoseGraphEdge> edges;
  std::vector<std::unique_ptr<Submap>> submaps;
  std::deque<int> active;  // Up to two overlapping submaps; front is the older.
  MatcherCache cache(options.matcher_cache_size, options.loop_search.branch_and_bound_depth);
  Pose2 global_from_local;
  Pose2 last_inserted;
  bool inserted_any = false;
  int loops_since_optimization = 0;
  const Eigen::Vector2f laser_in_base = dataset.info.laser.base_from_laser.translation().cast<float>();

  // Parallel to `edges`: dropped after an optimisation, and which closure an edge is.
  std::vector<bool> edge_rejected;
  std::vector<int> edge_closure;
  auto add_edge = [&](const PoseGraphEdge& edge, int closure) {
    edges.push_back(edge);
    edge_rejected.push_back(false);
    edge_closure.push_back(closure);
  };

  auto optimize = [&](int last_node, int iterations) {
    std::vector<Pose2> poses(global.begin(), global.begin() + last_node + 1);
    PoseGraphOptions graph = options.pose_graph;
    graph.max_iterations = iterations;
    for (int round = 0; round < 3; ++round) {
      std::vector<PoseGraphEdge> used;
      std::vector<size_t> ids;
      for (size_t k = 0; k < edges.size(); ++k) {
        if (!edge_rejected[k] && edges[k].to <= last_node) {
          used.push_back(edges[k]);
          ids.push_back(k);
        }
      }
      OptimizePoseGraph(&poses, used, graph);
      ++result.summary.optimizations;
      // Drop closures the optimised graph disagrees with, then solve again.
      int dropped = 0;
      for (size_t u = 0; u < used.size(); ++u) {
        if (used[u].kind != PoseGraphEdge::Kind::kLoop ||
            EdgeError(poses, used[u]) <= options.loop_reject_sigmas) {
          continue;
        }
        edge_rejected[ids[u]] = true;
        result.loop_closures[edge_closure[ids[u]]].rejected = true;
        ++dropped;
      }
      result.summary.loops_rejected += dropped;
      if (dropped == 0) break;
    }
    for (int k = 0; k <= last_node; ++k) global[k] = poses[k];
    global_from_local = global[last_node] * local[last_node].inverse();
  };

  // Robustness studies: the nodes that get a wrong closure, chosen up front.
  std::mt19937_64 wrong_rng(options.wrong_closures.seed);
  std::vector<int> wrong_at;
  if (options.wrong_closures.count > 0 && n > options.loop_min_node_gap + 1) {
    std::uniform_int_distribution<int> node(options.loop_min_node_gap, n - 1);
    for (int k = 0; k < options.wrong_closures.count; ++k) wrong_at.push_back(node(wrong_rng));
    std::sort(wrong_at.begin(), wrong_at.end());
  }
  size_t next_wrong = 0;

  for (int i = 0; i < n; ++i) {
    const FilteredScan& scan = result.scans[i];
    // Front end: predict with odometry, match against the older active submap.
    Pose2 predicted = i == 0 ? Pose2() : local[i - 1] * (odometry[i - 1].inverse() * odometry[i]);
    Pose2 matched = predicted;
    bool match_ok = false;
    if (!active.empty() && submaps[active.front()]->insertions >= 2) {
      const ProbabilityGrid& grid = submaps[active.front()]->grid;
      const MatchResult coarse = MatchCorrelative(grid, scan.hits_in_base, predicted, options.local_search);
      if (coarse.status == MatchStatus::kOk) {
        const MatchResult fine =
            RefineMatch(grid, scan.hits_in_base, coarse.map_from_base, predicted, options.refine);
        if (fine.status == MatchStatus::kOk && fine.score >= options.local_search.min_score) {
          matched = fine.map_from_base;
          match_ok = true;
        }
      }
    }
    if (i > 0) {
      if (match_ok) {
        ++result.summary.local_matches_ok;
      } else {
        ++result.summary.local_matches_fallback;
      }
    }
    local[i] = matched;
    global[i] = global_from_local * local[i];
    if (i > 0) {
      PoseGraphEdge edge;
      edge.from = i - 1;
      edge.to = i;
      edge.from_T_to = local[i - 1].inverse() * local[i];
      const double d = std::hypot(edge.from_T_to.x, edge.from_T_to.y);
      edge.sigma_translation_m =
          options.sequential_sigma_translation_m + options.sequential_sigma_translation_per_m * d;
      edge.sigma_rotation_rad = options.sequential_sigma_rotation_rad +
                                options.sequential_sigma_rotation_per_rad * std::abs(edge.from_T_to.yaw);
      if (!match_ok) {
        // Odometry only: trust it less.
        edge.sigma_translation_m *= 3.0;
        edge.sigma_rotation_rad *= 3.0;
      }
      add_edge(edge, -1);
    }

    // Insert into the active submaps when the robot has moved.
    const Pose2 since = last_inserted.inverse() * local[i];
    if (!inserted_any || std::hypot(since.x, since.y) >= options.insert_min_distance_m ||
        std::abs(since.yaw) >= options.insert_min_angle_rad) {
      if (active.empty() || submaps[active.back()]->insertions >= options.scans_per_submap / 2) {
        submaps.push_back(std::make_unique<Submap>(options.grid));
        submaps.back()->anchor_node = i;
        active.push_back(static_cast<int>(submaps.size()) - 1);
      }
      const auto hits = Transform(local[i], scan.hits_in_base);
      const auto misses = Transform(local[i], scan.misses_in_base);
      const Eigen::Vector2f sensor = (local[i] * laser_in_base.cast<double>()).cast<float>();
      for (int s : active) {
        Submap& submap = *submaps[s];
        submap.grid.InsertScan(hits, misses, sensor);
        submap.center_in_local =
            (submap.center_in_local * submap.insertions + local[i].translation()) / (submap.insertions + 1);
        ++submap.insertions;
        submap.last_node = i;
      }
      if (submaps[active.front()]->insertions >= options.scans_per_submap) {
        submaps[active.front()]->grid.Finish();
        active.pop_front();
      }
      last_inserted = local[i];
      inserted_any = true;
    }

    // Back end: search finished submaps for loop closures around the estimate.
    if (i % options.loop_closure_every_n_nodes == 0 && scan.hits_in_base.size() >= 20) {
      // Candidates: finished submaps near the estimate, nearest first, at most
      // loop_max_submaps_per_node of them (bounds the cost in dense areas).
      struct Candidate {
        double distance;
        size_t submap;
        Pose2 map_from_grid;
        bool operator<(const Candidate& other) const { return distance < other.distance; }
      };
      std::vector<Candidate> candidates;
      for (size_t s = 0; s < submaps.size(); ++s) {
        const Submap& submap = *submaps[s];
        if (!submap.grid.finished() || submap.last_node > i - options.loop_min_node_gap) continue;
        // The submap's grid frame (local at its time) placed in the map by its anchor.
        const Pose2 map_from_grid = global[submap.anchor_node] * local[submap.anchor_node].inverse();
        const double distance =
            ((map_from_grid.inverse() * global[i]).translation() - submap.center_in_local).norm();
        if (distance <= options.loop_max_distance_m) candidates.push_back({distance, s, map_from_grid});
      }
      std::sort(candidates.begin(), candidates.end());
      if (static_cast<int>(candidates.size()) > options.loop_max_submaps_per_node) {
        candidates.resize(options.loop_max_submaps_per_node);
      }
      for (const Candidate& candidate : candidates) {
        const size_t s = candidate.submap;
        const Submap& submap = *submaps[s];
        const Pose2 initial = candidate.map_from_grid.inverse() * global[i];
        ++result.summary.loop_searches;
        const MatchResult found = cache.Get(static_cast<int>(s), submap.grid)
                                      .Match(scan.hits_in_base, initial, options.loop_search);
        if (found.status != MatchStatus::kOk) continue;
        const MatchResult refined = RefineMatch(submap.grid, scan.hits_in_base, found.map_from_base,
                                                found.map_from_base, options.refine);
        if (refined.status != MatchStatus::kOk || refined.score < options.loop_search.min_score) continue;
        PoseGraphEdge edge;
        edge.kind = PoseGraphEdge::Kind::kLoop;
        edge.from = submap.anchor_node;
        edge.to = i;
        edge.from_T_to = local[submap.anchor_node].inverse() * refined.map_from_base;
        edge.sigma_translation_m = options.loop_sigma_translation_m;
        edge.sigma_rotation_rad = options.loop_sigma_rotation_rad;
        add_edge(edge, static_cast<int>(result.loop_closures.size()));
        result.loop_closures.push_back({i, submap.anchor_node, refined.score, false});
        ++result.summary.loops_found;
        ++loops_since_optimization;
      }
    }
    while (next_wrong < wrong_at.size() && wrong_at[next_wrong] == i) {
      ++next_wrong;
      std::uniform_int_distribution<int> older(0, i - options.loop_min_node_gap);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      const int j = older(wrong_rng);
      const double direction = 3.14159265358979323846 * unit(wrong_rng);
      PoseGraphEdge edge;
      edge.kind = PoseGraphEdge::Kind::kLoop;
      edge.from = j;
      edge.to = i;
      edge.from_T_to = global[j].inverse() * global[i] *
                       Pose2(options.wrong_closures.offset_m * std::cos(direction),
                             options.wrong_closures.offset_m * std::sin(direction), 0.3 * unit(wrong_rng));
      edge.sigma_translation_m = options.loop_sigma_translation_m;
      edge.sigma_rotation_rad = options.loop_sigma_rotation_rad;
      add_edge(edge, static_cast<int>(result.loop_closures.size()));
      result.loop_closures.push_back({i, j, 1.0, false, true});
      ++result.summary.injected_wrong;
      ++loops_since_optimization;
    }
    if (loops_since_optimization > 0 && (i + 1) % options.optimize_every_n_nodes == 0) {
      optimize(i, options.pose_graph.max_iterations);
      loops_since_optimization = 0;
    }
    if (progress && (i % 100 == 0 || i + 1 == n)) progress(i + 1, n);
  }
  optimize(n - 1, 4 * options.pose_graph.max_iterations);

  for (const LoopClosure& lc : result.loop_closures)
    result.summary.injected_wrong_rejected += lc.injected && lc.rejected;
  result.trajectory.reserve(n);
  for (int i = 0; i < n; ++i) result.trajectory.push_back({dataset.scans[i].t, global[i]});
  result.summary.nodes = n;
  result.summary.submaps = static_cast<int>(submaps.size());
  for (const auto& submap : submaps) result.summary.submap_memory_mb += submap->grid.MemoryBytes() / 1e6;
  result.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.summary.scans_per_second = n / std::max(1e-9, result.summary.seconds);
  return result;
}

}  // namespace twintag::mapping
