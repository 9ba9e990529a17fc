#include "twintag/qa/coverage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::qa {
namespace {

struct UsableTag {
  int id = 0;
  Eigen::Vector3d centre, normal;
  std::array<Eigen::Vector3d, 4> corners_in_map;
  double range_m = 0.0;
};

// Whether the straight 2D line from `from` to the tag passes no occupied
// cell, stopping short of the surface the tag is glued to. Unknown cells do
// not block: a SLAM map leaves some inside rooms.
bool LineOfSight(const mapping::OccupancyGrid& map, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const double res = map.resolution();
  const Eigen::Vector2d delta = to - from;
  const double length = delta.norm();
  const double stop = length - std::max(2.0 * res, 0.1);
  const Eigen::Vector2d along = delta / std::max(length, 1e-9);
  for (double s = 0.5 * res; s < stop; s += 0.5 * res) {
    const Eigen::Vector2i cell = map.CellOf(from + s * along);
    if (map.InBounds(cell.x(), cell.y()) && map.IsOccupied(cell.x(), cell.y())) return false;
  }
  return true;
}

bool SeenFrom(const UsableTag& tag, const Eigen::Isometry3d& camera_from_map,
              const Eigen::Vector3d& camera_in_map, const CameraModel& camera,
              const CoverageOptions& options) {
  const Eigen::Vector3d to_camera = camera_in_map - tag.centre;
  const double distance = to_camera.norm();
  if (distance > tag.range_m) return false;
  if (tag.normal.dot(to_camera) < std::cos(RadFromDeg(options.max_view_angle_deg)) * distance) return false;
  for (const Eigen::Vector3d& corner : tag.corners_in_map) {
    const auto px = camera.Project(camera_from_map * corner);
    if (!px || !camera.Contains(*px, options.image_margin_px)) return false;
  }
  return true;
}

}  // namespace

std::string CoverageOptions::Check() const {
  if (headings < 1 || headings > 3600) return "headings must be in [1, 3600]";
  if (cell_stride < 1 || cell_stride > 100) return "cell_stride must be in [1, 100]";
  if (!(min_pixels_per_cell > 0.0)) return "min_pixels_per_cell must be > 0";
  if (!(max_range_m >= 0.0)) return "max_range_m must be >= 0 (0 = from the image)";
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg < 90.0))
    return "max_view_angle_deg must be in (0, 90)";
  if (!(image_margin_px >= 0.0)) return "image_margin_px must be >= 0";
  return "";
}

namespace {

using TagPair = std::pair<const UsableTag*, const UsableTag*>;

// Each tag with the range at which its cells still span min_pixels_per_cell.
std::map<int, UsableTag> UsableTags(const tagdb::TagDatabase& database, const CameraModel& camera,
                                    int cells_across, const CoverageOptions& options,
                                    CoverageResult* result) {
  std::map<int, UsableTag> tags;
  for (const tagdb::TagRecord& t : database.tags) {
    UsableTag u;
    u.id = t.id;
    u.centre = t.map_from_tag.translation();
    u.normal = t.map_from_tag.linear().col(2);
    const auto corners = tagdb::TagCornersInTag(t.size_m);
    for (int k = 0; k < 4; ++k) u.corners_in_map[k] = t.map_from_tag * corners[k];
    u.range_m = std::min(camera.fx, camera.fy) * (t.size_m / cells_across) / options.min_pixels_per_cell;
    if (options.max_range_m > 0.0) u.range_m = std::min(u.range_m, options.max_range_m);
    result->max_range_m = std::max(result->max_range_m, u.range_m);
    tags[t.id] = u;
  }
  return tags;
}

// Per pair: can both tags be in sight from `at` at all (range, facing, line
// of sight)? The indices of those that can.
std::vector<size_t> CandidatePairs(const mapping::OccupancyGrid& map, const std::vector<TagPair>& pairs,
                                   const Eigen::Vector2d& at) {
  std::vector<size_t> candidates;
  for (size_t k = 0; k < pairs.size(); ++k) {
    bool ok = true;
    for (const UsableTag* t : {pairs[k].first, pairs[k].second}) {
      const Eigen::Vector2d to_tag = t->centre.head<2>() - at;
      if (to_tag.norm() > t->range_m + 0.5 || t->normal.head<2>().dot(-to_tag) <= 0.0 ||
          !LineOfSight(map, at, t->centre.head<2>())) {
        ok = false;
        break;
      }
    }
    if (ok) candidates.push_back(k);
  }
  return candidates;
}

// Of options.headings robot headings at `at`, how many see both tags of some
// pair; pair_used marks the pairs that were.
int GoodHeadings(const Eigen::Vector2d& at, const std::vector<TagPair>& pairs,
                 const std::vector<size_t>& candidates, const CameraModel& camera,
                 const Eigen::Isometry3d& base_from_camera, const CoverageOptions& options,
                 std::vector<char>* pair_used) {
  int good_headings = 0;
  if (candidates.empty()) return 0;
  for (int h = 0; h < options.headings; ++h) {
    const Pose2 map_from_base(at.x(), at.y(), 2.0 * kPi * h / options.headings);
    const Eigen::Isometry3d map_from_camera = map_from_base.ToIsometry3() * base_from_camera;
    const Eigen::Isometry3d camera_from_map = map_from_camera.inverse();
    bool any = false;
    for (size_t k : candidates) {
      if (SeenFrom(*pairs[k].first, camera_from_map, map_from_camera.translation(), camera, options) &&
          SeenFrom(*pairs[k].second, camera_from_map, map_from_camera.translation(), camera, options)) {
        (*pair_used)[k] = 1;
        any = true;
      }
    }
    good_headings += any ? 1 : 0;
  }
  return good_headings;
}

}  // namespace

CoverageResult ComputeCoverage(const mapping::OccupancyGrid& map, const tagdb::TagDatabase& database,
                               const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                               const CoverageOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, "coverage options: " + why);
  if (const std::string why = camera.Validate(); !why.empty()) throw InputError({}, "camera: " + why);
  int cells_across = 8;
  try {
    cells_across = tagdb::TagFamily::Create(database.family)->width_at_border();
  } catch (const std::invalid_argument&) {
    throw InputError({"", 0, "family"}, "unknown tag family '" + database.family + "'");
  }
  CoverageResult result;
  result.width = map.width();
  result.height = map.height();
  result.share.assign(static_cast<size_t>(map.width()) * map.height(), -1.0f);
  std::map<int, UsableTag> tags = UsableTags(database, camera, cells_across, options, &result);
  std::vector<TagPair> pairs;
  for (const auto& [a, b] : database.pairs) {
    if (!tags.count(a) || !tags.count(b)) {
      result.warnings.push_back("pair " + std::to_string(a) + "-" + std::to_string(b) +
                                " names a missing tag");
      continue;
    }
    pairs.emplace_back(&tags[a], &tags[b]);
    result.pairs.push_back({{a, b}, 0.0});
  }
  if (pairs.empty()) result.warnings.push_back("the database has no pairs: no dual-tag start-up anywhere");

  // Blocks of cell_stride x cell_stride cells, each scored at its centre.
  const double cell_area = map.resolution() * map.resolution();
  const int stride = options.cell_stride;
  for (int row0 = 0; row0 < map.height(); row0 += stride) {
    for (int col0 = 0; col0 < map.width(); col0 += stride) {
      const int row1 = std::min(row0 + stride, map.height()), col1 = std::min(col0 + stride, map.width());
      int free_cells = 0;
      for (int r = row0; r < row1; ++r)
        for (int c = col0; c < col1; ++c) free_cells += map.IsFree(c, r) ? 1 : 0;
      if (free_cells == 0) continue;
      const Eigen::Vector2d at = 0.5 * (map.CenterOf(col0, row0) + map.CenterOf(col1 - 1, row1 - 1));
      const double block_area = free_cells * cell_area;
      result.free_area_m2 += block_area;
      std::vector<char> pair_used(pairs.size(), 0);
      const int good_headings = GoodHeadings(at, pairs, CandidatePairs(map, pairs, at), camera,
                                             base_from_camera, options, &pair_used);
      const float share = static_cast<float>(good_headings) / static_cast<float>(options.headings);
      for (int r = row0; r < row1; ++r) {
        for (int c = col0; c < col1; ++c) {
          if (map.IsFree(c, r)) result.share[static_cast<size_t>(r) * map.width() + c] = share;
        }
      }
      if (good_headings > 0) result.covered_area_m2 += block_area;
      result.heading_weighted_m2 += block_area * share;
      for (size_t k = 0; k < pairs.size(); ++k) {
        if (pair_used[k]) result.pairs[k].area_m2 += block_area;
      }
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void WriteCoverage(const std::string& out_dir, const mapping::OccupancyGrid& map,
                   const tagdb::TagDatabase& database, const CoverageOptions& options,
                   const CoverageResult& result) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw JobError("cannot create " + out_dir + ": " + ec.message());
  // The map, row 0 at the bottom as in map.pgm's picture.
  cv::Mat image(map.height(), map.width(), CV_8UC3);
  for (int r = 0; r < map.height(); ++r) {
    for (int c = 0; c < map.width(); ++c) {
      cv::Vec3b& px = image.at<cv::Vec3b>(map.height() - 1 - r, c);
      const float share = result.share[static_cast<size_t>(r) * map.width() + c];
      if (map.IsOccupied(c, r)) {
        px = {0, 0, 0};
      } else if (!map.IsFree(c, r)) {
        px = {205, 205, 205};
      } else if (share <= 0.0f) {
        px = {215, 215, 250};  // No start-up here: pale red.
      } else {
        // Yellow (few headings) to green (all headings).
        const double s = std::clamp(static_cast<double>(share), 0.0, 1.0);
        px = {static_cast<uchar>(40), static_cast<uchar>(200 + 20 * s), static_cast<uchar>(250 * (1.0 - s))};
      }
    }
  }
  const int scale = std::max(1, std::min(4, 2000 / std::max(map.width(), map.height())));
  cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  auto to_pixel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d local = map.origin().inverse() * Eigen::Vector2d(p.head<2>());
    return cv::Point(static_cast<int>(local.x() / map.resolution() * scale),
                     static_cast<int>((map.height() - local.y() / map.resolution()) * scale));
  };
  for (const auto& [a, b] : database.pairs) {
    const tagdb::TagRecord* ta = database.Find(a);
    const tagdb::TagRecord* tb = database.Find(b);
    if (ta && tb) {
      cv::line(image, to_pixel(ta->map_from_tag.translation()), to_pixel(tb->map_from_tag.translation()),
               cv::Scalar(200, 60, 0), std::max(2, scale), cv::LINE_AA);
    }
  }
  for (const tagdb::TagRecord& t : database.tags) {
    const Eigen::Vector3d c = t.map_from_tag.translation();
    cv::circle(image, to_pixel(c), std::max(3, 2 * scale), cv::Scalar(200, 60, 0), cv::FILLED, cv::LINE_AA);
    cv::line(image, to_pixel(c), to_pixel(c + 0.4 * t.map_from_tag.linear().col(2)), cv::Scalar(200, 60, 0),
             std::max(1, scale / 2), cv::LINE_AA);
    cv::putText(image, std::to_string(t.id), to_pixel(c) + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX,
                0.35 * scale, cv::Scalar(120, 30, 0), 1, cv::LINE_AA);
  }
  const double covered = result.free_area_m2 > 0.0 ? result.covered_area_m2 / result.free_area_m2 : 0.0;
  char legend[200];
  std::snprintf(legend, sizeof(legend), "dual-tag start-up: %.0f%% of %.0f m2 free (green: all headings)",
                100.0 * covered, result.free_area_m2);
  cv::putText(image, legend, cv::Point(6, 6 + 12 * scale), cv::FONT_HERSHEY_SIMPLEX, 0.35 * scale,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw JobError("cannot encode coverage.png");
  WriteFileAtomically(out_dir + "/coverage.png", [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });

  nlohmann::json j;
  j["free_area_m2"] = result.free_area_m2;
  j["covered_area_m2"] = result.covered_area_m2;
  j["covered_share"] = covered;
  j["heading_weighted_share"] =
      result.free_area_m2 > 0.0 ? result.heading_weighted_m2 / result.free_area_m2 : 0.0;
  j["max_range_m"] = result.max_range_m;
  j["headings"] = options.headings;
  j["cell_stride"] = options.cell_stride;
  j["min_pixels_per_cell"] = options.min_pixels_per_cell;
  j["max_view_angle_deg"] = options.max_view_angle_deg;
  j["pairs"] = nlohmann::json::array();
  for (const PairCoverage& p : result.pairs) {
    j["pairs"].push_back({{"ids", {p.ids.first, p.ids.second}}, {"area_m2", p.area_m2}});
  }
  j["warnings"] = result.warnings;
  j["seconds"] = result.seconds;
  WriteStringAtomically(out_dir + "/coverage.json", j.dump(2) + "\n");
}

}  // namespace twintag::qa
