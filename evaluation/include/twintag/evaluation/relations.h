#pragma once
// The SLAM benchmark metric of Kümmerle et al. 2009 ("On measuring the
// accuracy of SLAM algorithms"): for every reference relation between two
// scans, compare it with the same relative motion taken from the estimated
// trajectory; report mean and standard deviation of the translational error
// norm and of the absolute rotational error.

#include <string>
#include <vector>

#include "twintag/common/pose2.h"
#include "twintag/common/trajectory.h"

namespace twintag::evaluation {

struct Relation {
  double t1 = 0.0;
  double t2 = 0.0;
  Pose2 t1_from_t2;  // Pose at t2 in the robot frame at t1.
  int line = 0;
};

// `t1 t2 x y z roll pitch yaw` per line; throws InputError.
std::vector<Relation> ReadRelations(const std::string& path);

struct RelationsOptions {
  double time_tolerance_s = 1e-5;  // Poses are matched to relation times within this.
  bool skip_missing = false;       // Evaluate on the relations whose poses exist.
};

struct RelationsResult {
  int relations = 0;  // Evaluated.
  int missing = 0;    // Relations whose t1 or t2 has no pose.
  double first_missing_t = 0.0;
  double trans_mean_m = 0.0, trans_std_m = 0.0, trans_max_m = 0.0;
  double rot_mean_deg = 0.0, rot_std_deg = 0.0, rot_max_deg = 0.0;

  std::string ToJson() const;
};

// Throws InputError when relations lack poses and `skip_missing` is off.
RelationsResult EvaluateRelations(const std::vector<TimedPose2>& poses,
                                  const std::vector<Relation>& relations, const RelationsOptions& options,
                                  const std::string& poses_file = "");

}  // namespace twintag::evaluation
