#include "twintag/mapping/map_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "local_slam.h"
#include "loop_closure_search.h"
#include "pose_graph_backend.h"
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

MapBuildResult BuildMap(const Dataset& dataset, const MapBuilderOptions& options,
                        const std::function<void(long, long)>& progress, ConstraintInjector* injector) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map options"}, why);
  const auto start = std::chrono::steady_clock::now();
  if (dataset.scans.empty())
    throw InputError({dataset.directory, 0, "scans.csv"}, "the dataset has no scans");

  MapBuildResult result;
  MapBuildSummary& summary = result.summary;
  const std::vector<Pose2> odometry = OdometryAtScans(dataset);
  result.scans = FilterScans(dataset, options.filter);
  const int n = static_cast<int>(dataset.scans.size());
  LocalSlam local(options, dataset.info.laser);
  LoopClosureSearch search(options);
  PoseGraphBackend backend(options, n);
  int loops_since_optimization = 0;
  for (int i = 0; i < n; ++i) {
    const FilteredScan& scan = result.scans[i];
    const LocalNode node = local.AddScan(i, scan, i == 0 ? Pose2() : odometry[i - 1].inverse() * odometry[i]);
    backend.AddNode(i, node.local_from_base);
    if (i > 0) {
      ++(node.matched ? summary.local_matches_ok : summary.local_matches_fallback);
      backend.AddSequentialEdge(i, local.local_from_base(i - 1), node.local_from_base, node.matched);
    }
    if (i % options.loop_closure_every_n_nodes == 0 && scan.hits_in_base.size() >= 20) {
      for (const FoundClosure& f : search.Search(i, scan, local, backend.global(), &summary.loop_searches)) {
        backend.AddLoopClosure(f.edge, f.closure);
        ++summary.loops_found;
        ++loops_since_optimization;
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
  backend.Optimize(n - 1, 4 * options.pose_graph.max_iterations, local.local_from_base(n - 1), &summary);

  result.loop_closures = backend.loop_closures();
  for (const LoopClosure& lc : result.loop_closures) summary.injected_rejected += lc.injected && lc.rejected;
  result.trajectory.reserve(n);
  for (int i = 0; i < n; ++i) result.trajectory.push_back({dataset.scans[i].t, backend.global()[i]});
  summary.nodes = n;
  summary.submaps = static_cast<int>(local.submaps().size());
  for (const auto& submap : local.submaps()) summary.submap_memory_mb += submap->grid.MemoryBytes() / 1e6;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.scans_per_second = n / std::max(1e-9, summary.seconds);
  return result;
}

}  // namespace twintag::mapping
