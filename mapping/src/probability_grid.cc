#include "twintag/mapping/probability_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ray_walk.h"

namespace twintag::mapping {

namespace {
float LogOdds(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
float FromLogOdds(float l) { return 1.0f - 1.0f / (1.0f + std::exp(l)); }
}  // namespace

std::string ProbabilityGridOptions::Check() const {
  if (!(resolution_m > 0.0)) return "resolution must be positive";
  if (!(hit_probability > 0.5 && hit_probability < 1.0)) return "hit_probability must be in (0.5, 1)";
  if (!(miss_probability > 0.0 && miss_probability < 0.5)) return "miss_probability must be in (0, 0.5)";
  if (!(min_probability > 0.0 && min_probability < 0.5)) return "min_probability must be in (0, 0.5)";
  if (!(max_probability > 0.5 && max_probability < 1.0)) return "max_probability must be in (0.5, 1)";
  return "";
}

ProbabilityGrid::ProbabilityGrid(const ProbabilityGridOptions& options)
    : options_(options),
      hit_log_odds_(LogOdds(options.hit_probability)),
      miss_log_odds_(LogOdds(options.miss_probability)),
      min_log_odds_(LogOdds(options.min_probability)),
      max_log_odds_(LogOdds(options.max_probability)) {}

Eigen::Vector2i ProbabilityGrid::CellOf(const Eigen::Vector2f& p) const {
  const double inv = 1.0 / options_.resolution_m;
  return {static_cast<int>(std::floor(p.x() * inv)), static_cast<int>(std::floor(p.y() * inv))};
}

Eigen::Vector2f ProbabilityGrid::CenterOf(const Eigen::Vector2i& cell) const {
  return ((cell.cast<double>().array() + 0.5) * options_.resolution_m).matrix().cast<float>();
}

bool ProbabilityGrid::IsKnown(const Eigen::Vector2i& cell) const {
  if (!InStorage(cell)) return false;
  return finished_ ? codes_[IndexOf(cell)] != 0 : !std::isnan(log_odds_[IndexOf(cell)]);
}

void ProbabilityGrid::Finish() {
  if (finished_) return;
  finished_ = true;
  const bool empty = min_known_.x() > max_known_.x();
  const Eigen::Vector2i size =
      empty ? Eigen::Vector2i(0, 0) : Eigen::Vector2i(max_known_ - min_known_ + Eigen::Vector2i::Ones());
  // 16 bits over [min_probability, max_probability]: steps of 1.3e-5 with
  // the defaults, far below what a scan match can tell apart.
  const double span = options_.max_probability - options_.min_probability;
  code_step_ = static_cast<float>(span / (kMaxCode - 1));
  std::vector<uint16_t> codes(static_cast<size_t>(size.x()) * size.y(), 0);
  for (int row = 0; row < size.y(); ++row) {
    for (int col = 0; col < size.x(); ++col) {
      const size_t from = IndexOf(min_known_ + Eigen::Vector2i(col, row));
      if (std::isnan(log_odds_[from])) continue;
      const double level = (probability_[from] - options_.min_probability) / span;
      codes[static_cast<size_t>(row) * size.x() + col] =
          static_cast<uint16_t>(1 + std::lround(std::clamp(level, 0.0, 1.0) * (kMaxCode - 1)));
    }
  }
  codes_.swap(codes);
  std::vector<float>().swap(log_odds_);
  std::vector<float>().swap(probability_);
  std::vector<uint32_t>().swap(stamp_);
  if (!empty) offset_ = min_known_;
  width_ = size.x();
  height_ = size.y();
}

size_t ProbabilityGrid::MemoryBytes() const {
  return log_odds_.capacity() * sizeof(float) + probability_.capacity() * sizeof(float) +
         stamp_.capacity() * sizeof(uint32_t) + codes_.capacity() * sizeof(uint16_t);
}

void ProbabilityGrid::GrowToInclude(const Eigen::Vector2i& cell) {
  if (InStorage(cell)) return;
  constexpr int kMargin = 64;
  Eigen::Vector2i lo = offset_, hi = offset_ + Eigen::Vector2i(width_ - 1, height_ - 1);
  if (width_ == 0) lo = hi = cell;
  lo = lo.cwiseMin(cell - Eigen::Vector2i::Constant(kMargin));
  hi = hi.cwiseMax(cell + Eigen::Vector2i::Constant(kMargin));
  const int new_width = hi.x() - lo.x() + 1, new_height = hi.y() - lo.y() + 1;
  std::vector<float> log_odds(static_cast<size_t>(new_width) * new_height,
                              std::numeric_limits<float>::quiet_NaN());
  std::vector<float> probability(log_odds.size(), static_cast<float>(options_.min_probability));
  std::vector<uint32_t> stamp(log_odds.size(), 0);
  for (int row = 0; row < height_; ++row) {
    for (int col = 0; col < width_; ++col) {
      const size_t from = static_cast<size_t>(row) * width_ + col;
      const size_t to =
          static_cast<size_t>(row + offset_.y() - lo.y()) * new_width + (col + offset_.x() - lo.x());
      log_odds[to] = log_odds_[from];
      probability[to] = probability_[from];
      stamp[to] = stamp_[from];
    }
  }
  log_odds_.swap(log_odds);
  probability_.swap(probability);
  stamp_.swap(stamp);
  offset_ = lo;
  width_ = new_width;
  height_ = new_height;
}

void ProbabilityGrid::Update(const Eigen::Vector2i& cell, float delta) {
  const size_t i = IndexOf(cell);
  if (stamp_[i] == insertions_) return;  // Already updated by this scan.
  stamp_[i] = insertions_;
  const float current = std::isnan(log_odds_[i]) ? 0.0f : log_odds_[i];
  log_odds_[i] = std::clamp(current + delta, min_log_odds_, max_log_odds_);
  probability_[i] = FromLogOdds(log_odds_[i]);
  if (min_known_.x() > max_known_.x()) {
    min_known_ = max_known_ = cell;
  } else {
    min_known_ = min_known_.cwiseMin(cell);
    max_known_ = max_known_.cwiseMax(cell);
  }
}

bool ProbabilityGrid::HoldsHit(const Eigen::Vector2i& cell) const {
  const float l = log_odds_[IndexOf(cell)];
  return !std::isnan(l) && l > 0.0f;
}

void ProbabilityGrid::Miss(const Eigen::Vector2i& cell) {
  // A pass-through never turns a cell with evidence of a hit into free
  // space: grazing beams would dot the walls they run along.
  if (options_.misses_keep_hits && HoldsHit(cell)) return;
  Update(cell, miss_log_odds_);
}

void ProbabilityGrid::InsertScan(const std::vector<Eigen::Vector2f>& hits_in_map,
                                 const std::vector<Eigen::Vector2f>& misses_in_map,
                                 const Eigen::Vector2f& sensor_in_map) {
  if (finished_) throw std::logic_error("ProbabilityGrid::InsertScan on a finished grid");
  ++insertions_;
  const Eigen::Vector2i origin = CellOf(sensor_in_map);
  GrowToInclude(origin);
  for (const auto& p : hits_in_map) GrowToInclude(CellOf(p));
  for (const auto& p : misses_in_map) GrowToInclude(CellOf(p));
  // Hits first, so a cell that is both a return and on another beam's path
  // counts as a hit for this scan.
  for (const auto& p : hits_in_map) Update(CellOf(p), hit_log_odds_);
  const auto miss = [&](const Eigen::Vector2i& cell) {
    Miss(cell);
    return true;
  };
  for (const auto& p : hits_in_map)
    internal::WalkRay(origin, CellOf(p), internal::Connectivity::kEight, miss);
  // A no-return ray stops at the first cell the submap holds occupied: a
  // dropout says nothing about what lies behind a wall.
  const auto miss_until_wall = [&](const Eigen::Vector2i& cell) {
    if (HoldsHit(cell)) return false;
    Miss(cell);
    return true;
  };
  for (const auto& p : misses_in_map) {
    if (internal::WalkRay(origin, CellOf(p), internal::Connectivity::kFour, miss_until_wall))
      miss_until_wall(CellOf(p));
  }
}

OccupancyGrid ProbabilityGrid::ToOccupancyGrid(double occupied_threshold, double free_threshold) const {
  if (min_known_.x() > max_known_.x()) return OccupancyGrid(1, 1, options_.resolution_m, Pose2());
  const Eigen::Vector2i size = max_known_ - min_known_ + Eigen::Vector2i::Ones();
  OccupancyGrid grid(
      size.x(), size.y(), options_.resolution_m,
      Pose2(min_known_.x() * options_.resolution_m, min_known_.y() * options_.resolution_m, 0.0));
  for (int row = 0; row < size.y(); ++row) {
    for (int col = 0; col < size.x(); ++col) {
      const Eigen::Vector2i cell = min_known_ + Eigen::Vector2i(col, row);
      if (!IsKnown(cell)) continue;
      const float p = Probability(cell);
      grid.set(col, row, p > occupied_threshold ? kOccupied : (p < free_threshold ? kFree : kUnknown));
    }
  }
  return grid;
}

}  // namespace twintag::mapping
