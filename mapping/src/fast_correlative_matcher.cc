#include "twintag/mapping/fast_correlative_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "twintag/common/angles.h"

namespace twintag::mapping {

std::string FastMatcherOptions::Check() const {
  if (branch_and_bound_depth < 1 || branch_and_bound_depth > 12)
    return "branch_and_bound_depth must be in 1..12";
  if (!(linear_window_m >= 0.0)) return "linear_window must be >= 0";
  if (!(angular_window_rad >= 0.0 && angular_window_rad <= kPi)) return "angular_window must be in [0, pi]";
  if (!(min_score >= 0.0 && min_score <= 1.0)) return "min_score must be in [0, 1]";
  if (min_points < 1) return "min_points must be >= 1";
  return "";
}

FastCorrelativeMatcher::FastCorrelativeMatcher(const ProbabilityGrid& grid, int depth)
    : resolution_(grid.resolution()) {
  const Eigen::Vector2i lo = grid.min_cell(), hi = grid.max_cell();
  const int pad = (1 << (depth - 1)) - 1;  // Blocks may start left of / below the grid.
  origin_ = lo - Eigen::Vector2i::Constant(pad);
  // Scores match ScoreMatch: unknown cells count as the grid's minimum probability.
  auto quantize = [](float p) { return static_cast<uint8_t>(std::lround(255.0f * p)); };
  Level base;
  base.width = std::max(1, hi.x() - origin_.x() + 1);
  base.height = std::max(1, hi.y() - origin_.y() + 1);
  base.outside = quantize(grid.Probability(lo - Eigen::Vector2i::Constant(1 << 20)));
  base.max_probability.assign(static_cast<size_t>(base.width) * base.height, base.outside);
  for (int y = 0; y < base.height; ++y) {
    for (int x = 0; x < base.width; ++x) {
      const Eigen::Vector2i cell = origin_ + Eigen::Vector2i(x, y);
      if (grid.IsKnown(cell))
        base.max_probability[static_cast<size_t>(y) * base.width + x] = quantize(grid.Probability(cell));
    }
  }
  levels_.push_back(std::move(base));
  for (int d = 1; d < depth; ++d) {
    const Level& previous = levels_.back();
    const int half = 1 << (d - 1);
    Level level;
    level.outside = previous.outside;
    level.width = previous.width;
    level.height = previous.height;
    level.max_probability.resize(previous.max_probability.size());
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        level.max_probability[static_cast<size_t>(y) * level.width + x] =
            std::max({previous.at(x, y), previous.at(x + half, y), previous.at(x, y + half),
                      previous.at(x + half, y + half)});
      }
    }
    levels_.push_back(std::move(level));
  }
}

size_t FastCorrelativeMatcher::MemoryBytes() const {
  size_t bytes = 0;
  for (const Level& level : levels_) bytes += level.max_probability.size();
  return bytes;
}

namespace {

// The scan's cells for one rotation, relative to the initial translation.
struct Rotation {
  double dyaw;
  std::vector<Eigen::Vector2i> cells;  // In level storage coordinates.
};

struct Candidate {
  int rotation, ox, oy, level, score;
};

// Leaves near an earlier answer, skipped when looking for a second place.
// Angles compare modulo a turn: a window of +-pi holds the same rotation at
// both ends.
struct Exclusion {
  bool active = false;
  int ox = 0, oy = 0;
  double dyaw = 0.0;
  int cells = 0;  // Half-widths.
  double radians = 0.0;
  bool Contains(const Candidate& c, double candidate_dyaw) const {
    return active && std::abs(c.ox - ox) <= cells && std::abs(c.oy - oy) <= cells &&
           std::abs(NormalizeAngle(candidate_dyaw - dyaw)) <= radians;
  }
};

}  // namespace

// Depth-first branch and bound over the max-pooled levels, children sorted
// best-first; blocks whose bound cannot beat the best are pruned.
class BranchAndBoundSearch {
 public:
  BranchAndBoundSearch(const FastCorrelativeMatcher& matcher, const std::vector<Rotation>& rotations,
                       int linear_cells)
      : levels_(matcher.levels_), rotations_(rotations), linear_cells_(linear_cells) {}

  // The best leaf scoring at least min_sum outside `excluded`; rotation -1
  // if none does.
  Candidate Run(int min_sum, const Exclusion& excluded = {}) const {
    const int depth = static_cast<int>(levels_.size());
    const int top_step = 1 << (depth - 1);
    int best_score = min_sum - 1;
    Candidate best{-1, 0, 0, 0, 0};
    std::vector<Candidate> stack;
    for (int r = 0; r < static_cast<int>(rotations_.size()); ++r) {
      for (int oy = -linear_cells_; oy <= linear_cells_; oy += top_step) {
        for (int ox = -linear_cells_; ox <= linear_cells_; ox += top_step) {
          stack.push_back({r, ox, oy, depth - 1, Score(r, depth - 1, ox, oy)});
        }
      }
    }
    std::sort(stack.begin(), stack.end(),
              [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    while (!stack.empty()) {  // Best on top.
      const Candidate c = stack.back();
      stack.pop_back();
      if (c.score <= best_score) continue;
      if (c.level == 0) {
        if (excluded.Contains(c, rotations_[c.rotation].dyaw)) continue;
        best_score = c.score;
        best = c;
        continue;
      }
      const int half = 1 << (c.level - 1);
      Candidate children[4];
      int k = 0;
      for (int dy = 0; dy <= half; dy += half) {
        for (int dx = 0; dx <= half; dx += half) {
          const int ox = c.ox + dx, oy = c.oy + dy;
          const bool outside = ox > linear_cells_ || oy > linear_cells_;
          children[k++] = {c.rotation, ox, oy, c.level - 1,
                           outside ? -1 : Score(c.rotation, c.level - 1, ox, oy)};
        }
      }
      std::sort(children, children + 4,
                [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
      for (const Candidate& child : children) {
        if (child.score > best_score) stack.push_back(child);
      }
    }
    return best;
  }

 private:
  int Score(int rotation, int level, int ox, int oy) const {
    int sum = 0;
    const FastCorrelativeMatcher::Level& l = levels_[level];
    for (const auto& c : rotations_[rotation].cells) sum += l.at(c.x() + ox, c.y() + oy);
    return sum;
  }

  const std::vector<FastCorrelativeMatcher::Level>& levels_;
  const std::vector<Rotation>& rotations_;
  int linear_cells_;
};

namespace {

// One search's set-up: the scan's cells for every rotation in the window.
struct SearchSetup {
  std::vector<Rotation> rotations;
  double angular_step = 0.0;
  int linear_cells = 0;
  int min_sum = 0;
};

}  // namespace

MatchResult FastCorrelativeMatcher::Match(const std::vector<Eigen::Vector2f>& hits_in_base,
                                          const Pose2& initial, const FastMatcherOptions& options) const {
  return MatchWithRunnerUp(hits_in_base, initial, options, -1.0, -1.0).best;
}

RunnerUpMatch FastCorrelativeMatcher::MatchWithRunnerUp(const std::vector<Eigen::Vector2f>& hits_in_base,
                                                        const Pose2& initial,
                                                        const FastMatcherOptions& options,
                                                        double separation_m, double separation_rad,
                                                        double runner_up_min_ratio) const {
  RunnerUpMatch out;
  MatchResult& result = out.best;
  result.map_from_base = initial;
  if (static_cast<int>(hits_in_base.size()) < options.min_points) {
    result.status = MatchStatus::kTooFewPoints;
    return out;
  }
  // The angular step moves the farthest point by one cell.
  double max_range = 0.0;
  for (const auto& p : hits_in_base) max_range = std::max(max_range, static_cast<double>(p.norm()));
  SearchSetup setup;
  setup.angular_step = std::max(
      1e-3,
      std::acos(std::clamp(1.0 - resolution_ * resolution_ / (2.0 * max_range * max_range), -1.0, 1.0)));
  const int angular_steps = static_cast<int>(std::ceil(options.angular_window_rad / setup.angular_step));
  setup.linear_cells = static_cast<int>(std::ceil(options.linear_window_m / resolution_));
  const double n = static_cast<double>(hits_in_base.size());
  setup.min_sum = static_cast<int>(std::ceil(options.min_score * 255.0 * n));

  const double inv = 1.0 / resolution_;
  for (int a = -angular_steps; a <= angular_steps; ++a) {
    Rotation r;
    r.dyaw = a * setup.angular_step;
    const Pose2 rotated(initial.x, initial.y, initial.yaw + r.dyaw);
    r.cells.reserve(hits_in_base.size());
    for (const auto& p : hits_in_base) {
      const Eigen::Vector2d q = rotated * p.cast<double>();
      r.cells.emplace_back(static_cast<int>(std::floor(q.x() * inv)) - origin_.x(),
                           static_cast<int>(std::floor(q.y() * inv)) - origin_.y());
    }
    setup.rotations.push_back(std::move(r));
  }
  const BranchAndBoundSearch search(*this, setup.rotations, setup.linear_cells);
  const Candidate best = search.Run(setup.min_sum);
  if (best.rotation < 0) {
    result.status = MatchStatus::kLowScore;
    result.message = "no candidate reached the minimum score";
    return out;
  }
  auto pose_of = [&](const Candidate& c) {
    return Pose2(initial.x + c.ox * resolution_, initial.y + c.oy * resolution_,
                 NormalizeAngle(initial.yaw + setup.rotations[c.rotation].dyaw));
  };
  result.map_from_base = pose_of(best);
  result.score = best.score / (255.0 * n);
  result.status = MatchStatus::kOk;
  if (separation_m < 0.0 || separation_rad < 0.0) return out;

  Exclusion near_best;
  near_best.active = true;
  near_best.ox = best.ox;
  near_best.oy = best.oy;
  near_best.dyaw = setup.rotations[best.rotation].dyaw;
  near_best.cells = static_cast<int>(std::floor(separation_m / resolution_));
  near_best.radians = separation_rad;
  const int runner_up_min_sum =
      std::max(setup.min_sum, static_cast<int>(std::ceil(runner_up_min_ratio * best.score)));
  const Candidate second = search.Run(runner_up_min_sum, near_best);
  if (second.rotation < 0) return out;
  out.has_runner_up = true;
  out.runner_up_grid_from_base = pose_of(second);
  out.runner_up_score = second.score / (255.0 * n);
  return out;
}

}  // namespace twintag::mapping
