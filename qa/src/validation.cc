#include "twintag/qa/validation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "twintag/common/angles.h"
#include "twintag/common/config.h"
#include "twintag/common/errors.h"
#include "twintag/tagdb/image_detection.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::qa {
namespace {

constexpr double kDeg = 180.0 / kPi;

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c, d);
  return buffer;
}

CheckResult Finish(CheckResult result, const std::string& summary) {
  result.summary = summary;
  result.status = result.problems.empty() ? CheckStatus::kPass : CheckStatus::kFail;
  return result;
}

Eigen::Vector2d Centre2d(const tagdb::TagRecord& tag) { return tag.map_from_tag.translation().head<2>(); }
Eigen::Vector3d Normal(const tagdb::TagRecord& tag) { return tag.map_from_tag.linear().col(2); }

// Distance from a point to the nearest occupied cell (its square), searched
// within `radius`; nullopt when none is that close.
std::optional<double> DistanceToOccupied(const mapping::OccupancyGrid& map, const Eigen::Vector2d& point,
                                         double radius) {
  const double res = map.resolution();
  const Eigen::Vector2i centre = map.CellOf(point);
  const int reach = static_cast<int>(std::ceil(radius / res)) + 1;
  std::optional<double> best;
  for (int row = centre.y() - reach; row <= centre.y() + reach; ++row) {
    for (int col = centre.x() - reach; col <= centre.x() + reach; ++col) {
      if (!map.InBounds(col, row) || !map.IsOccupied(col, row)) continue;
      const Eigen::Vector2d c = map.CenterOf(col, row);
      const double dx = std::max(std::abs(point.x() - c.x()) - 0.5 * res, 0.0);
      const double dy = std::max(std::abs(point.y() - c.y()) - 0.5 * res, 0.0);
      const double d = std::hypot(dx, dy);
      if (d <= radius && (!best || d < *best)) best = d;
    }
  }
  return best;
}

CheckResult CheckSchema(const tagdb::TagDatabase& database) {
  CheckResult r;
  r.name = "schema";
  try {
    tagdb::TagFamily::Create(database.family);
  } catch (const std::invalid_argument&) {
    r.problems.push_back("unknown tag family '" + database.family + "'");
  }
  std::set<int> ids;
  for (const tagdb::TagRecord& t : database.tags) {
    const std::string tag = "tag " + std::to_string(t.id);
    if (!ids.insert(t.id).second) r.problems.push_back(tag + ": duplicate id");
    if (!(t.size_m > 0.0) || !std::isfinite(t.size_m)) r.problems.push_back(tag + ": size must be > 0");
    const Eigen::Matrix3d rotation = t.map_from_tag.linear();
    if (!t.map_from_tag.matrix().allFinite() ||
        !(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
      r.problems.push_back(tag + ": pose is not a finite rigid transform");
    }
  }
  std::set<std::pair<int, int>> seen;
  for (const auto& [a, b] : database.pairs) {
    const std::string pair = "pair " + std::to_string(a) + "-" + std::to_string(b);
    if (!ids.count(a) || !ids.count(b)) r.problems.push_back(pair + ": names an unknown tag");
    if (a == b) r.problems.push_back(pair + ": a tag paired with itself");
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second) r.problems.push_back(pair + ": listed twice");
  }
  return Finish(r, std::to_string(database.tags.size()) + " tags, " + std::to_string(database.pairs.size()) +
                       " pairs, family " + database.family);
}

CheckResult CheckOnBoundary(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                            const ValidationOptions& options) {
  CheckResult r;
  r.name = "tags_on_boundary";
  r.unit = "m";
  r.limit = options.max_wall_distance_m;
  double worst = 0.0;
  for (const tagdb::TagRecord& t : database.tags) {
    const Eigen::Vector2d c = Centre2d(t);
    const std::string tag = "tag " + std::to_string(t.id);
    const Eigen::Vector2i cell = map.CellOf(c);
    if (!map.InBounds(cell.x(), cell.y())) {
      r.problems.push_back(tag + Format(" at (%.2f, %.2f) is outside the map", c.x(), c.y()));
      worst = std::numeric_limits<double>::infinity();
      continue;
    }
    const auto d = DistanceToOccupied(map, c, options.max_wall_distance_m);
    if (!d) {
      r.problems.push_back(tag +
                           Format(" at (%.2f, %.2f): no occupied cell within %.2f m (a tag in free space?)",
                                  c.x(), c.y(), options.max_wall_distance_m));
      worst = std::max(worst, options.max_wall_distance_m);  // At least; the search stops there.
    } else {
      worst = std::max(worst, *d);
    }
  }
  r.worst = worst;
  return Finish(
      r, Format("worst tag %.3f m from an occupied cell (limit %.3f m)", worst, options.max_wall_distance_m));
}

CheckResult CheckFacesFreeSpace(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                                const ValidationOptions& options) {
  CheckResult r;
  r.name = "tags_face_free_space";
  r.unit = "deg";
  r.limit = options.max_normal_tilt_deg;
  double worst_tilt = 0.0;
  const double res = map.resolution();
  for (const tagdb::TagRecord& t : database.tags) {
    const std::string tag = "tag " + std::to_string(t.id);
    const Eigen::Vector3d n = Normal(t);
    const double tilt = std::asin(std::clamp(std::abs(n.z()), 0.0, 1.0)) * kDeg;
    worst_tilt = std::max(worst_tilt, tilt);
    if (tilt > options.max_normal_tilt_deg) {
      r.problems.push_back(tag + Format(": normal tilted %.1f deg off horizontal (limit %.1f)", tilt,
                                        options.max_normal_tilt_deg));
      continue;
    }
    const Eigen::Vector2d facing = n.head<2>().normalized();
    const Eigen::Vector2d c = Centre2d(t);
    // Start past the surface the tag is on, walk to the probe distance.
    const double start = options.max_wall_distance_m + res;
    for (double s = start; s <= std::max(start, options.free_probe_m) + 1e-9; s += 0.5 * res) {
      const Eigen::Vector2d p = c + s * facing;
      const Eigen::Vector2i cell = map.CellOf(p);
      if (!map.InBounds(cell.x(), cell.y()) || !map.IsFree(cell.x(), cell.y())) {
        const char* what = !map.InBounds(cell.x(), cell.y())    ? "outside the map"
                           : map.IsOccupied(cell.x(), cell.y()) ? "occupied"
                                                                : "unknown";
        r.problems.push_back(tag + Format(": %.2f m in front of it (%.2f, %.2f) is ", s, p.x(), p.y()) +
                             what + " (facing a wall, or the normal is flipped?)");
        break;
      }
    }
  }
  r.worst = worst_tilt;
  return Finish(r, Format("free space %.2f m in front of every tag checked; worst normal tilt %.1f deg",
                          options.free_probe_m, worst_tilt));
}

CheckResult CheckPairs(const tagdb::TagDatabase& database, const ValidationOptions& options) {
  CheckResult r;
  r.name = "pairs";
  r.unit = "m";
  const tagdb::PairOptions& p = options.pairs;
  if (database.pairs.empty()) {
    r.problems.push_back("no pairs: dual-tag start-up is impossible with this database");
  }
  double shortest = std::numeric_limits<double>::infinity(), worst_angle = 0.0, worst_offset = 0.0;
  for (const auto& [a, b] : database.pairs) {
    const tagdb::TagRecord* ta = database.Find(a);
    const tagdb::TagRecord* tb = database.Find(b);
    if (!ta || !tb) continue;  // The schema check names it.
    const std::string pair = "pair " + std::to_string(a) + "-" + std::to_string(b);
    const Eigen::Vector3d ca = ta->map_from_tag.translation(), cb = tb->map_from_tag.translation();
    const Eigen::Vector3d na = Normal(*ta), nb = Normal(*tb);
    // The dual-tag fix uses the two positions in the floor plane.
    const double baseline = (cb - ca).head<2>().norm();
    const double angle = std::acos(std::clamp(na.dot(nb), -1.0, 1.0)) * kDeg;
    const double offset = std::max(std::abs(na.dot(cb - ca)), std::abs(nb.dot(ca - cb)));
    shortest = std::min(shortest, baseline);
    worst_angle = std::max(worst_angle, angle);
    worst_offset = std::max(worst_offset, offset);
    if (baseline < p.min_distance_m || baseline > p.max_distance_m) {
      r.problems.push_back(pair + Format(": baseline %.3f m in the floor plane, outside [%.2f, %.2f] m",
                                         baseline, p.min_distance_m, p.max_distance_m));
    }
    if (angle > p.max_angle_deg) {
      r.problems.push_back(
          pair + Format(": normals %.1f deg apart (limit %.1f): not on one face", angle, p.max_angle_deg));
    }
    if (offset > p.max_offset_m) {
      r.problems.push_back(pair +
                           Format(": %.3f m off each other's plane (limit %.3f)", offset, p.max_offset_m));
    }
  }
  if (!std::isfinite(shortest)) shortest = 0.0;
  r.worst = shortest;
  return Finish(
      r, std::to_string(database.pairs.size()) +
             Format(" pairs; shortest baseline %.3f m, worst normal angle %.2f deg, worst plane offset "
                    "%.3f m",
                    shortest, worst_angle, worst_offset));
}

double LargestSigma(const Eigen::Matrix3d& block) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (block + block.transpose()));
  return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

CheckResult CheckCovariances(const tagdb::TagDatabase& database, const ValidationOptions& options) {
  CheckResult r;
  r.name = "covariances";
  r.unit = "m";
  r.limit = options.max_position_sigma_m;
  double worst_position = 0.0, worst_rotation = 0.0;
  for (const tagdb::TagRecord& t : database.tags) {
    const std::string tag = "tag " + std::to_string(t.id);
    if (!t.covariance) {
      r.problems.push_back(tag + ": no covariance (the localizer weighs fixes by it; re-survey)");
      continue;
    }
    const double position = LargestSigma(t.covariance->topLeftCorner<3, 3>());
    const double rotation = LargestSigma(t.covariance->bottomRightCorner<3, 3>()) * kDeg;
    worst_position = std::max(worst_position, position);
    worst_rotation = std::max(worst_rotation, rotation);
    if (position > options.max_position_sigma_m) {
      r.problems.push_back(
          tag + Format(": position 1-sigma %.4f m (limit %.4f)", position, options.max_position_sigma_m));
    }
    if (rotation > options.max_rotation_sigma_deg) {
      r.problems.push_back(
          tag + Format(": rotation 1-sigma %.2f deg (limit %.2f)", rotation, options.max_rotation_sigma_deg));
    }
  }
  r.worst = worst_position;
  return Finish(r, Format("largest 1-sigma: position %.4f m (limit %.4f), rotation %.3f deg (limit %.2f)",
                          worst_position, options.max_position_sigma_m, worst_rotation,
                          options.max_rotation_sigma_deg));
}

CheckResult CheckStoredReprojection(const tagdb::TagDatabase& database, const ValidationOptions& options) {
  CheckResult r;
  r.name = "stored_reprojection";
  r.unit = "px";
  r.limit = options.max_reprojection_rms_px;
  double worst = 0.0;
  int with_rms = 0;
  for (const tagdb::TagRecord& t : database.tags) {
    if (!t.reprojection_rms_px) continue;
    ++with_rms;
    worst = std::max(worst, *t.reprojection_rms_px);
    if (*t.reprojection_rms_px > options.max_reprojection_rms_px) {
      r.problems.push_back("tag " + std::to_string(t.id) +
                           Format(": surveyed with %.3f px RMS (limit %.2f)", *t.reprojection_rms_px,
                                  options.max_reprojection_rms_px));
    }
  }
  r.worst = worst;
  CheckResult done = Finish(r, std::to_string(with_rms) + " tags with a survey RMS; worst " +
                                   Format("%.3f px (limit %.2f)", worst, options.max_reprojection_rms_px));
  if (with_rms == 0) done.status = CheckStatus::kSkipped;
  return done;
}

}  // namespace

std::string ValidationOptions::Check() const {
  if (!(max_wall_distance_m > 0.0)) return "max_wall_distance_m must be > 0";
  if (!(free_probe_m > 0.0)) return "free_probe_m must be > 0";
  if (!(max_normal_tilt_deg >= 0.0 && max_normal_tilt_deg <= 90.0))
    return "max_normal_tilt_deg must be in [0, 90]";
  if (const std::string why = pairs.Check(); !why.empty()) return why;
  if (!(max_position_sigma_m > 0.0)) return "max_position_sigma_m must be > 0";
  if (!(max_rotation_sigma_deg > 0.0)) return "max_rotation_sigma_deg must be > 0";
  if (!(max_reprojection_rms_px > 0.0)) return "max_reprojection_rms_px must be > 0";
  if (const std::string why = detector.Check(); !why.empty()) return "detector: " + why;
  if (threads < 0) return "threads must be >= 0";
  return "";
}

ValidationOptions ReadValidationOptions(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  ValidationOptions o;
  o.max_wall_distance_m = root.GetDouble("max_wall_distance_m", o.max_wall_distance_m);
  o.free_probe_m = root.GetDouble("free_probe_m", o.free_probe_m);
  o.max_normal_tilt_deg = root.GetDouble("max_normal_tilt_deg", o.max_normal_tilt_deg);
  o.pairs.min_distance_m = root.GetDouble("pair_min_distance_m", o.pairs.min_distance_m);
  o.pairs.max_distance_m = root.GetDouble("pair_max_distance_m", o.pairs.max_distance_m);
  o.pairs.max_angle_deg = root.GetDouble("pair_max_angle_deg", o.pairs.max_angle_deg);
  o.pairs.max_offset_m = root.GetDouble("pair_max_offset_m", o.pairs.max_offset_m);
  o.max_position_sigma_m = root.GetDouble("max_position_sigma_m", o.max_position_sigma_m);
  o.max_rotation_sigma_deg = root.GetDouble("max_rotation_sigma_deg", o.max_rotation_sigma_deg);
  o.max_reprojection_rms_px = root.GetDouble("max_reprojection_rms_px", o.max_reprojection_rms_px);
  root.CheckAllKeysUsed();
  if (const std::string why = o.Check(); !why.empty()) throw InputError({path, 0, ""}, why);
  return o;
}

bool ValidationReport::AllPassed() const { return Failed() == 0; }

int ValidationReport::Failed() const {
  return static_cast<int>(std::count_if(checks.begin(), checks.end(),
                                        [](const CheckResult& c) { return c.status == CheckStatus::kFail; }));
}

ValidationReport ValidateMapAndTags(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                                    const ValidationOptions& options) {
  if (const std::string why = options.Check(); !why.empty())
    throw InputError({}, "validation options: " + why);
  ValidationReport report;
  report.checks.push_back(CheckSchema(database));
  report.checks.push_back(CheckOnBoundary(map, database, options));
  report.checks.push_back(CheckFacesFreeSpace(map, database, options));
  report.checks.push_back(CheckPairs(database, options));
  report.checks.push_back(CheckCovariances(database, options));
  report.checks.push_back(CheckStoredReprojection(database, options));
  return report;
}

CheckResult CheckDatasetReprojection(const Dataset& dataset, const std::vector<TimedPose3>& trajectory,
                                     const tagdb::TagDatabase& database, const ValidationOptions& options,
                                     std::vector<std::string>* warnings) {
  const std::string info_path = dataset.PathOf("dataset.yaml");
  if (!dataset.camera || !dataset.info.camera) {
    throw InputError({info_path, 0, "camera"}, "the dataset has no camera: its images cannot be checked");
  }
  std::vector<TimedPose2> map_from_base;
  map_from_base.reserve(trajectory.size());
  for (const TimedPose3& p : trajectory) map_from_base.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  tagdb::DetectorOptions detector = options.detector;
  detector.family = database.family;
  const std::vector<tagdb::ImageDetections> found =
      tagdb::DetectInImages(dataset, detector, options.threads, options.progress);
  const Eigen::Isometry3d base_from_camera = dataset.info.camera->base_from_camera;
  struct Sum {
    double squared = 0.0;
    int detections = 0;
  };
  std::map<int, Sum> per_tag;
  std::map<int, int> unknown;
  int covered = 0, unreadable = 0;
  for (size_t i = 0; i < found.size(); ++i) {
    if (!found[i].readable) {
      ++unreadable;
      if (unreadable <= 5) warnings->push_back("image does not decode: " + dataset.images[i].file);
      continue;
    }
    const auto pose = InterpolatePose(map_from_base, dataset.images[i].t);
    if (!pose) continue;
    ++covered;
    const Eigen::Isometry3d camera_from_map = (pose->ToIsometry3() * base_from_camera).inverse();
    for (const tagdb::TagDetection& d : found[i].detections) {
      const tagdb::TagRecord* tag = database.Find(d.id);
      if (!tag) {
        ++unknown[d.id];
        continue;
      }
      const auto corners = tagdb::TagCornersInTag(tag->size_m);
      const Eigen::Isometry3d camera_from_tag = camera_from_map * tag->map_from_tag;
      double squared = 0.0;
      bool projected = true;
      for (int k = 0; k < 4; ++k) {
        const auto px = dataset.camera->Project(camera_from_tag * corners[k]);
        if (!px) {
          projected = false;
          break;
        }
        squared += (*px - d.corners_px[k]).squaredNorm();
      }
      if (!projected) continue;  // The database puts it behind the camera: counted as a miss below.
      per_tag[d.id].squared += squared;
      per_tag[d.id].detections += 4;
    }
  }
  if (!found.empty() && covered == 0) {
    throw InputError({info_path, 0, ""}, "the trajectory covers none of the dataset's image times");
  }
  CheckResult r;
  r.name = "dataset_reprojection";
  r.unit = "px";
  r.limit = options.max_reprojection_rms_px;
  double worst = 0.0;
  int worst_id = -1;
  for (const auto& [id, sum] : per_tag) {
    const double rms = std::sqrt(sum.squared / sum.detections);
    if (rms > worst) {
      worst = rms;
      worst_id = id;
    }
    if (rms > options.max_reprojection_rms_px) {
      r.problems.push_back("tag " + std::to_string(id) +
                           Format(": %.2f px RMS over %.0f detections (limit %.2f): moved since the survey?",
                                  rms, sum.detections / 4.0, options.max_reprojection_rms_px));
    }
  }
  for (const tagdb::TagRecord& t : database.tags) {
    if (!per_tag.count(t.id))
      warnings->push_back("tag " + std::to_string(t.id) + " is not seen in the dataset");
  }
  for (const auto& [id, count] : unknown) {
    warnings->push_back("tag " + std::to_string(id) + " is seen " + std::to_string(count) +
                        " time(s) but is not in the database");
  }
  r.worst = worst;
  CheckResult done =
      Finish(r, std::to_string(per_tag.size()) + " tags seen in " + std::to_string(covered) +
                    " images; worst tag " + std::to_string(worst_id) +
                    Format(" at %.3f px RMS (limit %.2f)", worst, options.max_reprojection_rms_px));
  if (per_tag.empty()) {
    done.status = CheckStatus::kFail;
    done.problems.push_back("no database tag is seen in the dataset's images");
  }
  return done;
}

std::string ValidationReportJson(const ValidationReport& report) {
  nlohmann::json j;
  j["passed"] = report.AllPassed();
  j["failed_checks"] = report.Failed();
  j["checks"] = nlohmann::json::array();
  for (const CheckResult& c : report.checks) {
    nlohmann::json k;
    k["name"] = c.name;
    k["status"] = c.status == CheckStatus::kPass   ? "pass"
                  : c.status == CheckStatus::kFail ? "fail"
                                                   : "skipped";
    k["summary"] = c.summary;
    k["problems"] = c.problems;
    k["worst"] = c.worst ? nlohmann::json(*c.worst) : nlohmann::json();
    k["limit"] = c.limit ? nlohmann::json(*c.limit) : nlohmann::json();
    k["unit"] = c.unit;
    j["checks"].push_back(k);
  }
  j["warnings"] = report.warnings;
  return j.dump(2) + "\n";
}

}  // namespace twintag::qa
