#include "twintag/mapping/occupancy_integration.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "ray_walk.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {

std::string OccupancyIntegrationOptions::Check() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) return "resolution must be positive";
  if (!(insert_min_distance_m >= 0.0) || !(insert_min_angle_rad >= 0.0)) return "motion filter must be >= 0";
  if (min_hits < 1) return "min_hits must be >= 1";
  return "";
}

namespace {

// Hit and pass-through counters on a fixed window of the cell lattice, and
// whether a ray the policy trusts cleared the cell.
class CountGrid {
 public:
  CountGrid(const Eigen::Vector2i& min_cell, const Eigen::Vector2i& max_cell)
      : offset_(min_cell),
        width_(max_cell.x() - min_cell.x() + 1),
        height_(max_cell.y() - min_cell.y() + 1),
        hits_(static_cast<size_t>(width_) * height_, 0),
        misses_(hits_.size(), 0),
        cleared_(hits_.size(), 0) {}

  uint16_t hits(const Eigen::Vector2i& cell) const { return hits_[IndexOf(cell)]; }
  uint16_t misses(const Eigen::Vector2i& cell) const { return misses_[IndexOf(cell)]; }
  bool cleared(const Eigen::Vector2i& cell) const { return cleared_[IndexOf(cell)] != 0; }
  void AddHit(const Eigen::Vector2i& cell) { Increment(&hits_[IndexOf(cell)]); }
  void AddMiss(const Eigen::Vector2i& cell) { Increment(&misses_[IndexOf(cell)]); }
  void Clear(const Eigen::Vector2i& cell) { cleared_[IndexOf(cell)] = 1; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  size_t IndexOf(const Eigen::Vector2i& cell) const {
    return static_cast<size_t>(cell.y() - offset_.y()) * width_ + (cell.x() - offset_.x());
  }
  static void Increment(uint16_t* count) {
    if (*count < std::numeric_limits<uint16_t>::max()) ++*count;
  }

  Eigen::Vector2i offset_;
  int width_, height_;
  std::vector<uint16_t> hits_, misses_;
  std::vector<uint8_t> cleared_;
};

// The scans kept by the motion filter (always the last one).
std::vector<size_t> InsertedScans(const std::vector<TimedPose2>& map_from_base,
                                  const OccupancyIntegrationOptions& options) {
  std::vector<size_t> inserted;
  Pose2 last_inserted;
  for (size_t i = 0; i < map_from_base.size(); ++i) {
    const Pose2 since = last_inserted.inverse() * map_from_base[i].pose;
    if (!inserted.empty() && std::hypot(since.x, since.y) < options.insert_min_distance_m &&
        std::abs(since.yaw) < options.insert_min_angle_rad && i + 1 != map_from_base.size()) {
      continue;
    }
    inserted.push_back(i);
    last_inserted = map_from_base[i].pose;
  }
  return inserted;
}

class CellIndex {
 public:
  explicit CellIndex(double resolution_m) : inverse_resolution_(1.0 / resolution_m) {}
  Eigen::Vector2i operator()(const Eigen::Vector2d& p) const {
    return Eigen::Vector2i(static_cast<int>(std::floor(p.x() * inverse_resolution_)),
                           static_cast<int>(std::floor(p.y() * inverse_resolution_)));
  }

 private:
  double inverse_resolution_;
};

// Every cell a ray can reach, so the counters never grow.
std::pair<Eigen::Vector2i, Eigen::Vector2i> ReachableCells(const std::vector<size_t>& inserted,
                                                           const std::vector<TimedPose2>& map_from_base,
                                                           const std::vector<FilteredScan>& scans,
                                                           const Pose2& base_from_laser,
                                                           const CellIndex& cell_of) {
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector2i hi = Eigen::Vector2i::Constant(std::numeric_limits<int>::min());
  const auto include = [&](const Eigen::Vector2i& c) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  };
  for (size_t i : inserted) {
    const Pose2& pose = map_from_base[i].pose;
    include(cell_of(pose * base_from_laser.translation()));
    for (const auto& p : scans[i].hits_in_base) include(cell_of(pose * p.cast<double>()));
    for (const auto& p : scans[i].misses_in_base) include(cell_of(pose * p.cast<double>()));
  }
  return {lo, hi};
}

// A return stopped this close to its end met the wall it hit.
constexpr int kOwnWallCells = 2;

// A wall: occupied, and hit at least as often as rays passed through it (a
// person who walked by is hit a few times and crossed by many rays later).
bool Solid(const CountGrid& counts, const Eigen::Vector2i& cell, int min_hits) {
  const uint16_t hits = counts.hits(cell);
  return hits >= min_hits && hits >= counts.misses(cell);
}

// Three passes: every return and the rays to it are counted; then the rays
// clear free space, a return's only up to the first wall it crosses (one
// that ends beyond a wall went through it: a pose a little off at a grazing
// angle), a no-return's up to the first cell any return landed in.
void CountRays(const std::vector<size_t>& inserted, const std::vector<TimedPose2>& map_from_base,
               const std::vector<FilteredScan>& scans, const Pose2& base_from_laser, const CellIndex& cell_of,
               int min_hits, CountGrid* counts, OccupancyIntegrationSummary* summary) {
  const auto miss = [&](const Eigen::Vector2i& c) {
    counts->AddMiss(c);
    return true;
  };
  for (size_t i : inserted) {
    const Pose2& pose = map_from_base[i].pose;
    const Eigen::Vector2i sensor = cell_of(pose * base_from_laser.translation());
    for (const auto& p : scans[i].hits_in_base) {
      const Eigen::Vector2i end = cell_of(pose * p.cast<double>());
      counts->AddHit(end);
      internal::WalkRay(sensor, end, internal::Connectivity::kEight, miss);
      ++summary->returns;
    }
  }
  for (size_t i : inserted) {
    const Pose2& pose = map_from_base[i].pose;
    const Eigen::Vector2i sensor = cell_of(pose * base_from_laser.translation());
    for (const auto& p : scans[i].hits_in_base) {
      const Eigen::Vector2i end = cell_of(pose * p.cast<double>());
      Eigen::Vector2i previous = sensor, stopped_at = end;
      // Bresenham's diagonal steps could slip between two wall cells that
      // touch at a corner: such a step stops the ray too.
      const auto clear_until_wall = [&](const Eigen::Vector2i& c) {
        if (Solid(*counts, c, min_hits) || (c.x() != previous.x() && c.y() != previous.y() &&
                                            Solid(*counts, {c.x(), previous.y()}, min_hits) &&
                                            Solid(*counts, {previous.x(), c.y()}, min_hits))) {
          stopped_at = c;
          return false;
        }
        previous = c;
        counts->Clear(c);
        return true;
      };
      // Stopped by the wall it hit (a grazing beam) is the usual case.
      if (!internal::WalkRay(sensor, end, internal::Connectivity::kEight, clear_until_wall) &&
          (end - stopped_at).cwiseAbs().maxCoeff() > kOwnWallCells) {
        ++summary->return_rays_through_walls;
      }
    }
  }
  const auto clear_until_return = [&](const Eigen::Vector2i& c) {
    if (counts->hits(c) > 0) return false;
    counts->Clear(c);
    return true;
  };
  for (size_t i : inserted) {
    const Pose2& pose = map_from_base[i].pose;
    const Eigen::Vector2i sensor = cell_of(pose * base_from_laser.translation());
    for (const auto& p : scans[i].misses_in_base) {
      const Eigen::Vector2i end = cell_of(pose * p.cast<double>());
      ++summary->no_return_rays;
      if (!internal::WalkRay(sensor, end, internal::Connectivity::kFour, clear_until_return) ||
          !clear_until_return(end)) {
        ++summary->no_return_rays_stopped;
      }
    }
  }
}

// The grid cropped to the cells with evidence (rays that stopped early
// reserved more): occupied with min_hits returns, free with only misses,
// otherwise unknown (never free).
OccupancyGrid ToOccupancyGrid(const CountGrid& counts, const Eigen::Vector2i& lo, const Eigen::Vector2i& hi,
                              const OccupancyIntegrationOptions& options,
                              OccupancyIntegrationSummary* summary) {
  Eigen::Vector2i known_lo = hi, known_hi = lo;
  for (int row = 0; row < counts.height(); ++row) {
    for (int col = 0; col < counts.width(); ++col) {
      const Eigen::Vector2i cell = lo + Eigen::Vector2i(col, row);
      if (counts.hits(cell) == 0 && counts.misses(cell) == 0 && !counts.cleared(cell)) continue;
      known_lo = known_lo.cwiseMin(cell);
      known_hi = known_hi.cwiseMax(cell);
    }
  }
  if (known_lo.x() > known_hi.x())
    return OccupancyGrid(1, 1, options.resolution_m, Pose2());  // No ray at all.
  const Eigen::Vector2i size = known_hi - known_lo + Eigen::Vector2i::Ones();
  OccupancyGrid grid(size.x(), size.y(), options.resolution_m,
                     Pose2(known_lo.x() * options.resolution_m, known_lo.y() * options.resolution_m, 0.0));
  for (int row = 0; row < size.y(); ++row) {
    for (int col = 0; col < size.x(); ++col) {
      const Eigen::Vector2i cell = known_lo + Eigen::Vector2i(col, row);
      if (counts.hits(cell) >= options.min_hits) {
        grid.set(col, row, kOccupied);
        ++summary->occupied_cells;
      } else if (counts.hits(cell) == 0 && counts.cleared(cell)) {
        grid.set(col, row, kFree);
        ++summary->free_cells;
      }
    }
  }
  return grid;
}

}  // namespace

OccupancyGrid IntegrateScans(const std::vector<TimedPose2>& map_from_base,
                             const std::vector<FilteredScan>& scans, const Pose2& base_from_laser,
                             const OccupancyIntegrationOptions& options,
                             OccupancyIntegrationSummary* summary_out) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map export"}, why);
  if (map_from_base.size() != scans.size()) {
    throw JobError("occupancy integration: " + std::to_string(map_from_base.size()) + " poses for " +
                   std::to_string(scans.size()) + " scans");
  }
  OccupancyIntegrationSummary summary;
  const CellIndex cell_of(options.resolution_m);
  const std::vector<size_t> inserted = InsertedScans(map_from_base, options);
  summary.scans_inserted = static_cast<int>(inserted.size());
  if (inserted.empty()) {  // No scans.
    if (summary_out) *summary_out = summary;
    return OccupancyGrid(1, 1, options.resolution_m, Pose2());
  }
  const auto [lo, hi] = ReachableCells(inserted, map_from_base, scans, base_from_laser, cell_of);
  constexpr double kMaxCells = 4e8;  // 1.6 GB of counters: a trajectory gone astray, not a building.
  if (static_cast<double>(hi.x() - lo.x() + 1) * (hi.y() - lo.y() + 1) > kMaxCells) {
    throw JobError("the map would span " + std::to_string((hi.x() - lo.x() + 1) * options.resolution_m) +
                   " x " + std::to_string((hi.y() - lo.y() + 1) * options.resolution_m) + " m");
  }
  CountGrid counts(lo, hi);
  CountRays(inserted, map_from_base, scans, base_from_laser, cell_of, options.min_hits, &counts, &summary);
  const OccupancyGrid grid = ToOccupancyGrid(counts, lo, hi, options, &summary);
  if (summary_out) *summary_out = summary;
  return grid;
}

}  // namespace twintag::mapping
