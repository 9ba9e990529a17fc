#pragma once
// Timed poses and the TUM trajectory format ("t x y z qx qy qz qw").

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "twintag/common/pose2.h"

namespace twintag {

struct TimedPose2 {
  double t = 0.0;
  Pose2 pose;
};

struct TimedPose3 {
  double t = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// Reads a TUM file; '#' lines and blank lines are skipped. Timestamps must
// not decrease. Throws InputError with the line.
std::vector<TimedPose3> ReadTum(const std::string& path);
void WriteTum(const std::string& path, const std::vector<TimedPose3>& poses);
void WriteTum(const std::string& path, const std::vector<TimedPose2>& poses);

// A TUM file, or a EuRoC/ASL pose CSV ("timestamp [ns],x,y,z,qx,qy,qz,qw",
// as motion-capture exports write them; t in seconds), told apart by the
// first data line. Throws InputError with the line.
std::vector<TimedPose3> ReadPoseTrack(const std::string& path);

// Linear in translation, slerp in rotation, between the neighbours of t;
// nullopt outside the span or when they are more than max_gap_s apart.
std::optional<Eigen::Isometry3d> InterpolatePose3(const std::vector<TimedPose3>& poses, double t,
                                                  double max_gap_s);

// Pose at time t by interpolation between the two neighbours; nullopt
// outside [front.t, back.t] or when they are more than max_gap_s apart.
// `poses` must be sorted by t.
std::optional<Pose2> InterpolatePose(const std::vector<TimedPose2>& poses, double t,
                                     double max_gap_s = std::numeric_limits<double>::infinity());

}  // namespace twintag
