#pragma once
// A growable 2D occupancy probability grid (log-odds per cell) for SLAM
// submaps: scans are inserted as hit cells at their returns and miss cells
// along each beam, Bresenham-traced from the sensor. A no-return ray (traced
// 4-connected, so it cannot slip through a diagonal wall) stops at the first
// cell that holds more hits than misses, and marks no obstacle.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "twintag/mapping/occupancy_grid.h"

namespace twintag::mapping {

struct ProbabilityGridOptions {
  double resolution_m = 0.05;
  double hit_probability = 0.55;   // Evidence of one return.
  double miss_probability = 0.49;  // Evidence of one pass-through.
  double min_probability = 0.12;   // Clamp, so cells can always change their mind.
  double max_probability = 0.97;
  // true: a miss leaves a cell that holds more hits than misses as it is.
  // Off for matching: people walking by must fade from a submap (ACES 0.0381
  // m with it, 0.0365 without; CSAIL 0.0364 / 0.0358); in the exported map a
  // miss never erases a hit (occupancy_integration.h).
  bool misses_keep_hits = false;

  std::string Check() const;
};

class ProbabilityGrid {
 public:
  explicit ProbabilityGrid(const ProbabilityGridOptions& options = {});

  double resolution() const { return options_.resolution_m; }
  // Cell containing a map-frame point; cells are indexed on an infinite lattice.
  Eigen::Vector2i CellOf(const Eigen::Vector2f& point_in_map) const;
  Eigen::Vector2f CenterOf(const Eigen::Vector2i& cell) const;

  // Occupancy probability; min_probability for cells never observed.
  float Probability(const Eigen::Vector2i& cell) const;
  bool IsKnown(const Eigen::Vector2i& cell) const;

  // Throws std::logic_error once the grid is finished.
  void InsertScan(const std::vector<Eigen::Vector2f>& hits_in_map,
                  const std::vector<Eigen::Vector2f>& misses_in_map, const Eigen::Vector2f& sensor_in_map);

  // No more insertions: storage shrinks to the known cells and keeps only
  // the probability, on 16 bits (2 bytes a cell instead of 12, without the
  // growth margin). Probability answers within 1e-5; IsKnown as before.
  void Finish();
  bool finished() const { return finished_; }
  size_t MemoryBytes() const;

  // Known extent as [min_cell, max_cell] (inclusive); empty grid: min > max.
  Eigen::Vector2i min_cell() const { return min_known_; }
  Eigen::Vector2i max_cell() const { return max_known_; }
  int num_insertions() const { return insertions_; }

  // Trinary export: p > occupied -> occupied, p < free -> free, unknown else.
  OccupancyGrid ToOccupancyGrid(double occupied_threshold = 0.65, double free_threshold = 0.4) const;

 private:
  void GrowToInclude(const Eigen::Vector2i& cell);
  size_t IndexOf(const Eigen::Vector2i& cell) const;
  bool InStorage(const Eigen::Vector2i& cell) const;
  void Update(const Eigen::Vector2i& cell, float log_odds_delta);
  bool HoldsHit(const Eigen::Vector2i& cell) const;  // More evidence of hits than of misses.
  void Miss(const Eigen::Vector2i& cell);

  ProbabilityGridOptions options_;
  float hit_log_odds_, miss_log_odds_, min_log_odds_, max_log_odds_;
  Eigen::Vector2i offset_{0, 0};  // Lattice cell of storage (0, 0).
  int width_ = 0, height_ = 0;
  std::vector<float> log_odds_;     // NaN = unknown.
  std::vector<float> probability_;  // Cached from log_odds_: matching reads cells millions of times.
  std::vector<uint32_t> stamp_;     // Last insertion that touched the cell (one update per scan).
  // Once finished, only codes_: 0 unknown, else 1 + the probability on 16
  // bits between min_probability and max_probability.
  static constexpr int kMaxCode = 65535;
  std::vector<uint16_t> codes_;
  float code_step_ = 0.0f;
  bool finished_ = false;
  uint32_t insertions_ = 0;
  Eigen::Vector2i min_known_{1, 1}, max_known_{0, 0};
};

// Inline: the scan matchers read cells millions of times a second, from
// other translation units.
inline bool ProbabilityGrid::InStorage(const Eigen::Vector2i& cell) const {
  const int x = cell.x() - offset_.x(), y = cell.y() - offset_.y();
  return x >= 0 && y >= 0 && x < width_ && y < height_;
}

inline size_t ProbabilityGrid::IndexOf(const Eigen::Vector2i& cell) const {
  return static_cast<size_t>(cell.y() - offset_.y()) * width_ + (cell.x() - offset_.x());
}

inline float ProbabilityGrid::Probability(const Eigen::Vector2i& cell) const {
  if (!InStorage(cell)) return static_cast<float>(options_.min_probability);
  if (finished_) {
    const uint16_t code = codes_[IndexOf(cell)];
    return static_cast<float>(options_.min_probability) + (code == 0 ? 0.0f : (code - 1) * code_step_);
  }
  return probability_[IndexOf(cell)];
}

}  // namespace twintag::mapping
