#pragma once
// The commissioning map builder: 2D graph SLAM over a dataset's scans.
// Front end: each scan is matched (correlative search, then Ceres) against
// the older of two overlapping active submaps, with the odometry as prior and
// as fallback. Back end: finished submaps are searched for loop closures by
// branch and bound around the current estimate; accepted closures join a
// Ceres pose graph over all scan nodes with a robust loss, and closures the
// optimised graph disagrees with are dropped.

#include <functional>

#include "twintag/common/dataset.h"
#include "twintag/mapping/map_build_result.h"
#include "twintag/mapping/map_builder_options.h"
#include "twintag/mapping/pose_graph.h"

namespace twintag::mapping {

// Throws InputError for datasets it cannot map (no scans, no valid ranges).
MapBuildResult BuildMap(const Dataset& dataset, const MapBuilderOptions& options,
                        const std::function<void(long done, long total)>& progress = {});

}  // namespace twintag::mapping
