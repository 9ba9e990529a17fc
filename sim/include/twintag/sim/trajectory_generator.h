#pragma once
// Turns the world's waypoints into a smooth, dynamically limited truth
// trajectory for an omni or differential-drive robot.

#include <vector>

#include "twintag/common/pose2.h"
#include "twintag/sim/world.h"

namespace twintag::sim {

struct TruthSample {
  double t = 0.0;
  Pose2 map_from_base;
  // Body-frame velocities commanded at this sample (for motion blur).
  double forward_mps = 0.0;
  double lateral_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool teleported = false;  // The robot was put down here (kidnap).
};

struct Kidnap {
  double t_start = 0.0;  // Picked up.
  double t_end = 0.0;    // Put down and moving again.
  Pose2 from;
  Pose2 to;
};

// A waypoint with `stop`: the paper's path points, where the experiments
// take their particle snapshots.
struct PathStop {
  int waypoint = 0;       // Index into robot.path.
  double t_arrive = 0.0;  // At rest at the requested heading.
  double t_leave = 0.0;
  Pose2 map_from_base;
};

struct TruthTrajectory {
  double dt_s = 0.005;
  std::vector<TruthSample> samples;
  std::vector<Kidnap> kidnaps;
  std::vector<PathStop> stops;

  double duration() const { return samples.empty() ? 0.0 : samples.back().t; }
  // Pose at time t, interpolated, never across a teleport.
  Pose2 PoseAt(double t) const;
  const TruthSample& SampleAt(double t) const;
};

// Throws InputError (naming robot.path[i]) if a waypoint cannot be reached.
TruthTrajectory GenerateTrajectory(const RobotSpec& robot, const std::string& world_file,
                                   double dt_s = 0.005);

}  // namespace twintag::sim
