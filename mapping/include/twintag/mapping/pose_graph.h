#pragma once
// The SLAM back end: a 2D pose graph over scan nodes, solved with Ceres.
// Edges are relative poses with standard deviations; loop closures get a
// robust loss so a wrong one cannot drag the map. Ceres stays in the .cc.

#include <string>
#include <vector>

#include "twintag/common/pose2.h"

namespace twintag::mapping {

struct PoseGraphEdge {
  enum class Kind { kSequential, kLoop };
  Kind kind = Kind::kSequential;
  int from = 0;  // Node indices.
  int to = 0;
  Pose2 from_T_to;  // Measured pose of `to` in the frame of `from`.
  double sigma_translation_m = 0.05;
  double sigma_rotation_rad = 0.01;
  // A translation the measurement barely constrains (a scan matched in a
  // corridor): the sigma along `weak_axis_yaw` (in the `to` node's frame) is
  // this instead. 0: isotropic.
  double sigma_weak_translation_m = 0.0;
  double weak_axis_yaw = 0.0;
};

struct PoseGraphOptions {
  double loop_loss_scale = 1.0;  // Cauchy scale on the whitened loop residual (in sigmas).
  int max_iterations = 50;
  int threads = 1;  // More threads change the summation order: results would vary run to run.

  std::string Check() const;
};

enum class SolveStatus { kConverged, kNoConvergence, kFailed };

struct PoseGraphSummary {
  SolveStatus status = SolveStatus::kFailed;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
  double seconds = 0.0;
  std::string message;
};

// Optimises `poses` in place; the fixed nodes are held (the gauge: node 0,
// and one node of every part of the graph no edge joins to it).
PoseGraphSummary OptimizePoseGraph(std::vector<Pose2>* poses, const std::vector<PoseGraphEdge>& edges,
                                   const PoseGraphOptions& options,
                                   const std::vector<int>& fixed_nodes = {0});

// Whitened residual norm of an edge at the current poses (for outlier checks).
double EdgeError(const std::vector<Pose2>& poses, const PoseGraphEdge& edge);

}  // namespace twintag::mapping
