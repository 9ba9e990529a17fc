#include "twintag/evaluation/relations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "time_index.h"
#include "twintag/common/angles.h"
#include "twintag/common/csv.h"
#include "twintag/common/errors.h"

namespace twintag::evaluation {

std::vector<Relation> ReadRelations(const std::string& path) {
  std::vector<Relation> out;
  ReadNumberRows(path, {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"},
                 [&](const std::vector<double>& v, int line) {
                   Relation r;
                   r.t1 = v[0];
                   r.t2 = v[1];
                   r.t1_from_t2 = {v[2], v[3], v[7]};
                   r.line = line;
                   out.push_back(r);
                 });
  if (out.empty()) throw InputError({path, 0, ""}, "no relations in file");
  return out;
}

namespace {

void MeanStdMax(const std::vector<double>& values, double* mean, double* std_dev, double* max) {
  double sum = 0.0, sum_sq = 0.0;
  *max = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
    *max = std::max(*max, v);
  }
  const double n = static_cast<double>(std::max<size_t>(1, values.size()));
  *mean = sum / n;
  *std_dev = std::sqrt(std::max(0.0, sum_sq / n - *mean * *mean));
}

}  // namespace

RelationsResult EvaluateRelations(const std::vector<TimedPose2>& poses,
                                  const std::vector<Relation>& relations, const RelationsOptions& options,
                                  const std::string& poses_file) {
  const TimeIndex by_time(poses, [](const TimedPose2& p) { return p.t; });

  RelationsResult result;
  std::vector<double> trans_errors, rot_errors;
  for (const Relation& r : relations) {
    const long a = by_time.Find(r.t1, options.time_tolerance_s);
    const long b = by_time.Find(r.t2, options.time_tolerance_s);
    if (a < 0 || b < 0) {
      if (result.missing++ == 0) result.first_missing_t = a < 0 ? r.t1 : r.t2;
      continue;
    }
    const Pose2 estimated = poses[a].pose.inverse() * poses[b].pose;
    const Pose2 error = r.t1_from_t2.inverse() * estimated;
    trans_errors.push_back(std::hypot(error.x, error.y));
    rot_errors.push_back(DegFromRad(std::abs(NormalizeAngle(error.yaw))));
  }
  if (result.missing > 0 && !options.skip_missing) {
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer),
                  "%d of %zu relations have no pose (first at t = %.6f); "
                  "pass --skip-missing to evaluate the rest",
                  result.missing, relations.size(), result.first_missing_t);
    throw InputError({poses_file, 0, ""}, buffer);
  }
  result.relations = static_cast<int>(trans_errors.size());
  if (result.relations == 0) throw InputError({poses_file, 0, ""}, "no relation could be evaluated");
  MeanStdMax(trans_errors, &result.trans_mean_m, &result.trans_std_m, &result.trans_max_m);
  MeanStdMax(rot_errors, &result.rot_mean_deg, &result.rot_std_deg, &result.rot_max_deg);
  return result;
}

std::string RelationsResult::ToJson() const {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "{\"relations\": %d, \"missing\": %d, \"translation_m\": {\"mean\": %.6f, \"std\": %.6f, "
                "\"max\": %.6f}, "
                "\"rotation_deg\": {\"mean\": %.6f, \"std\": %.6f, \"max\": %.6f}}",
                relations, missing, trans_mean_m, trans_std_m, trans_max_m, rot_mean_deg, rot_std_deg,
                rot_max_deg);
  return buffer;
}

}  // namespace twintag::evaluation
