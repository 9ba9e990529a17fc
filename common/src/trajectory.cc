#include "twintag/common/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"
#include "twintag/common/errors.h"

namespace twintag {

std::vector<TimedPose3> ReadTum(const std::string& path) {
  std::vector<TimedPose3> poses;
  ReadNumberRows(
      path, {"t", "x", "y", "z", "qx", "qy", "qz", "qw"}, [&](const std::vector<double>& v, int line) {
        if (!poses.empty() && v[0] < poses.back().t)
          throw InputError({path, line, "t"}, "timestamp goes backwards");
        TimedPose3 timed;
        timed.t = v[0];
        try {
          timed.pose = IsometryFromTranslationQuaternion({v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]});
        } catch (const std::invalid_argument&) {
          throw InputError({path, line, "qw"}, "quaternion has zero norm");
        }
        poses.push_back(timed);
      });
  return poses;
}

namespace {
void WriteTumLine(std::ostream& out, double t, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t,
                pose.translation().x(), pose.translation().y(), pose.translation().z(), q.x(), q.y(), q.z(),
                q.w());
  out << buffer;
}
}  // namespace

void WriteTum(const std::string& path, const std::vector<TimedPose3>& poses) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "# t x y z qx qy qz qw\n";
    for (const TimedPose3& p : poses) WriteTumLine(out, p.t, p.pose);
  });
}

void WriteTum(const std::string& path, const std::vector<TimedPose2>& poses) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "# t x y z qx qy qz qw\n";
    for (const TimedPose2& p : poses) WriteTumLine(out, p.t, p.pose.ToIsometry3());
  });
}

std::optional<Pose2> InterpolatePose(const std::vector<TimedPose2>& poses, double t) {
  if (poses.empty() || t < poses.front().t || t > poses.back().t) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const TimedPose2& p, double time) { return p.t < time; });
  if (after == poses.begin()) return after->pose;
  const auto before = after - 1;
  const double span = after->t - before->t;
  if (span <= 0.0) return after->pose;
  return Interpolate(before->pose, after->pose, (t - before->t) / span);
}

}  // namespace twintag
