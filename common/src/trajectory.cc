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

std::vector<TimedPose3> ReadPoseTrack(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, ""}, "cannot open");
  std::string line;
  bool csv = false;
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    csv = line.find(',') != std::string::npos;
    break;
  }
  if (!csv) return ReadTum(path);
  in.clear();
  in.seekg(0);
  std::vector<TimedPose3> poses;
  const char* kFields[] = {"timestamp", "x", "y", "z", "qx", "qy", "qz", "qw"};
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string_view> fields = SplitCsvLine(line);
    if (number == 1 && fields.size() == 8 && fields[0].find("timestamp") != std::string_view::npos) continue;
    if (fields.size() != 8) {
      throw InputError({path, number, ""}, "expected 8 fields (timestamp [ns],x,y,z,qx,qy,qz,qw), found " +
                                               std::to_string(fields.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!ParseDouble(fields[i], &v[i])) throw InputError({path, number, kFields[i]}, "not a number");
    }
    TimedPose3 timed;
    timed.t = v[0] * 1e-9;
    if (!poses.empty() && timed.t < poses.back().t) {
      throw InputError({path, number, "timestamp"}, "timestamp goes backwards");
    }
    try {
      timed.pose = IsometryFromTranslationQuaternion({v[1], v[2], v[3]}, {v[4], v[5], v[6], v[7]});
    } catch (const std::invalid_argument&) {
      throw InputError({path, number, "qw"}, "quaternion has zero norm");
    }
    poses.push_back(timed);
  }
  return poses;
}

std::optional<Eigen::Isometry3d> InterpolatePose3(const std::vector<TimedPose3>& poses, double t,
                                                  double max_gap_s) {
  if (poses.empty() || t < poses.front().t || t > poses.back().t) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const TimedPose3& p, double time) { return p.t < time; });
  if (after == poses.begin()) return after->pose;
  const auto before = after - 1;
  if (after->t - before->t > max_gap_s) return std::nullopt;
  const double a = (t - before->t) / std::max(1e-12, after->t - before->t);
  const Eigen::Quaterniond q0(before->pose.linear()), q1(after->pose.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q0.slerp(a, q1).normalized().toRotationMatrix();
  out.translation() = (1.0 - a) * before->pose.translation() + a * after->pose.translation();
  return out;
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

std::optional<Pose2> InterpolatePose(const std::vector<TimedPose2>& poses, double t, double max_gap_s) {
  if (poses.empty() || t < poses.front().t || t > poses.back().t) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const TimedPose2& p, double time) { return p.t < time; });
  if (after == poses.begin()) return after->pose;
  const auto before = after - 1;
  const double span = after->t - before->t;
  if (span > max_gap_s) return std::nullopt;
  if (span <= 0.0) return after->pose;
  return Interpolate(before->pose, after->pose, (t - before->t) / span);
}

}  // namespace twintag
