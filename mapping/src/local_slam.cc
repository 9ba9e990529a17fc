#include "local_slam.h"

#include <algorithm>
#include <cmath>

#include "twintag/mapping/ray_contradiction.h"

namespace twintag::mapping {

namespace {

std::vector<Eigen::Vector2f> Transform(const Pose2& pose, const std::vector<Eigen::Vector2f>& points) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((pose * p.cast<double>()).cast<float>());
  return out;
}

}  // namespace

LocalSlam::LocalSlam(const MapBuilderOptions& options, const LaserSpec& laser)
    : options_(options),
      laser_in_base_(laser.base_from_laser.translation().cast<float>()),
      breaks_(options.breaks),
      odometry_scale_(options.odometry_scale) {
  rescue_search_.branch_and_bound_depth = 4;  // Blocks of 8 cells: the window is a metre or two.
  rescue_search_.linear_window_m =
      std::max(options.local_search.linear_window_m, options.breaks.rescue_linear_window_m);
  rescue_search_.angular_window_rad =
      std::max(options.local_search.angular_window_rad, options.breaks.rescue_angular_window_rad);
  rescue_search_.min_score = options.local_search.min_score;
  rescue_search_.min_points = options.local_search.min_points;
}

MatchResult LocalSlam::Rescue(const ProbabilityGrid& grid, const FilteredScan& scan, const Pose2& predicted) {
  if (!rescue_matcher_)
    rescue_matcher_ = std::make_unique<FastCorrelativeMatcher>(grid, rescue_search_.branch_and_bound_depth);
  const MatchResult coarse = rescue_matcher_->Match(scan.hits_in_base, predicted, rescue_search_);
  return Refine(grid, scan, coarse, coarse.map_from_base, rescue_search_.min_score);
}

MatchResult LocalSlam::Refine(const ProbabilityGrid& grid, const FilteredScan& scan,
                              const MatchResult& coarse, const Pose2& prior, double min_score) const {
  if (coarse.status != MatchStatus::kOk) return coarse;
  MatchResult fine = RefineMatch(grid, scan.hits_in_base, coarse.map_from_base, prior, refine_);
  if (fine.status == MatchStatus::kOk && fine.score < min_score) fine.status = MatchStatus::kLowScore;
  return fine;
}

MatchResult LocalSlam::MatchAgainst(const ProbabilityGrid& grid, const FilteredScan& scan,
                                    const Pose2& predicted, const CorrelativeMatcherOptions& window) const {
  const MatchResult coarse = MatchCorrelative(grid, scan.hits_in_base, predicted, window);
  return Refine(grid, scan, coarse, predicted, window.min_score);
}

LocalNode LocalSlam::AddScan(int node, const FilteredScan& scan, const Pose2& raw_odom_delta) {
  const Pose2 odom_delta =
      options_.apply_odometry_scale ? odometry_scale_.Correct(raw_odom_delta) : raw_odom_delta;
  const Pose2 predicted = node == 0 ? Pose2() : local_[node - 1] * odom_delta;
  breaks_.SeeScan(scan.t);
  // In a fast turn the odometry's rotation lags the laser's by more than the
  // small window (MIT CSAIL: 0.38 rad between two scans): search wider and
  // let the scan, not the prior, set the angle.
  const double turn = std::abs(odom_delta.yaw);
  refine_ = options_.refine;
  refine_.rotation_weight /= 1.0 + turn / options_.local.prior_turn_scale_rad;
  CorrelativeMatcherOptions window = options_.local_search;
  window.angular_window_rad =
      std::min(options_.local.max_angular_window_rad,
               window.angular_window_rad + options_.local.angular_window_per_rad * turn);
  odometry_since_anchor_ = odometry_since_anchor_ * odom_delta;
  LocalNode out{predicted};
  if (!active_.empty() && submaps_[active_.front()]->insertions >= 2) {
    const ProbabilityGrid& grid = submaps_[active_.front()]->grid;
    MatchResult match = MatchAgainst(grid, scan, predicted, window);
    bool fits = match.status == MatchStatus::kOk && !breaks_.IsSuspect(match.score);
    if (!fits && breaks_.Ready()) {
      // Before calling the scan a misfit, look wider: stale odometry or a
      // fast turn put the true pose outside the small window; and from the
      // last scan the small window matched, by the odometry since.
      const MatchResult small = match;
      auto fits_wide = [&](const MatchResult& m) {
        return m.status == MatchStatus::kOk && !breaks_.IsSuspect(m.score);
      };
      MatchResult wide = Rescue(grid, scan, predicted);
      if (!fits_wide(wide) && anchor_node_ >= 0 && anchor_node_ != node - 1)
        wide = Rescue(grid, scan, local_[anchor_node_] * odometry_since_anchor_);
      fits = fits_wide(wide);
      // A place in the wide window barely better than the predicted one (a
      // corridor, a poor scan) is no evidence against the odometry.
      const bool better =
          small.status != MatchStatus::kOk || wide.score >= small.score + options_.breaks.rescue_min_gain;
      match = fits && !better ? small : wide;
      out.rescued = fits && better;
      out.suspect = !fits;
    } else if (fits) {
      anchor_node_ = node;
      odometry_since_anchor_ = Pose2();
    }
    if (match.status == MatchStatus::kOk && !out.suspect) {
      out.local_from_base = match.map_from_base;
      out.matched = true;
      out.degenerate = match.held_degenerate;
      breaks_.Accept(match.score);
      // A sample is enough for a median; every scan would cost a ray walk each.
      constexpr int kContradictionSampleEvery = 5;
      if (accepted_++ % kContradictionSampleEvery == 0) {
        typical_contradiction_.Add(FractionContradicted(grid, scan, laser_in_base_, match.map_from_base,
                                                        options_.join.contradiction));
      }
    }
  }
  odometry_scale_.AddScan(raw_odom_delta, out.local_from_base,
                          out.matched && !out.degenerate && !out.rescued);
  local_.push_back(out.local_from_base);
  if (out.suspect) {
    const int run = breaks_.SuspectRun() + 1;
    if (!breaks_.AddSuspect(scan.t, odom_delta))
      return out;  // Kept out of the submaps: it fits nowhere near.
    if (breaks_.RunFollowsCrossedGap()) {
      out.gap_restart = true;  // The run and the scans after it: by the odometry across the gap.
      FinishActiveSubmaps();
    } else {
      out.break_first_node = node - run + 1;
      StartPiece();
    }
  }
  const Pose2 since = last_inserted_.inverse() * out.local_from_base;
  if (!inserted_any_ || std::hypot(since.x, since.y) >= options_.submaps.insert_min_distance_m ||
      std::abs(since.yaw) >= options_.submaps.insert_min_angle_rad) {
    Insert(node, scan);
  }
  return out;
}

void FractionMedian::Add(double fraction) {
  if (std::isnan(fraction)) return;
  ++bins_[static_cast<size_t>(std::lround(1000.0 * std::clamp(fraction, 0.0, 1.0)))];
  ++count_;
}

double FractionMedian::Median() const {
  long seen = 0;
  for (size_t bin = 0; bin < bins_.size(); ++bin) {
    seen += bins_[bin];
    if (count_ > 0 && 2 * seen >= count_) return 0.001 * static_cast<double>(bin);
  }
  return -1.0;
}

void LocalSlam::FinishActiveSubmaps() {
  rescue_matcher_.reset();
  odometry_scale_.Break();
  anchor_node_ = -1;
  for (int s : active_) submaps_[s]->grid.Finish();
  active_.clear();
  inserted_any_ = false;
  breaks_.Reset();
}

void LocalSlam::StartPiece() {
  FinishActiveSubmaps();
  ++piece_;
}

void LocalSlam::Insert(int node, const FilteredScan& scan) {
  const Pose2& pose = local_[node];
  rescue_matcher_.reset();
  if (active_.empty() || submaps_[active_.back()]->insertions >= options_.submaps.scans_per_submap / 2) {
    submaps_.push_back(std::make_unique<Submap>(options_.grid));
    submaps_.back()->anchor_node = node;
    submaps_.back()->piece = piece_;
    active_.push_back(static_cast<int>(submaps_.size()) - 1);
  }
  const auto hits = Transform(pose, scan.hits_in_base);
  const auto misses = Transform(pose, scan.misses_in_base);
  const Eigen::Vector2f sensor = (pose * laser_in_base_.cast<double>()).cast<float>();
  for (int s : active_) {
    Submap& submap = *submaps_[s];
    submap.grid.InsertScan(hits, misses, sensor);
    submap.center_in_local =
        (submap.center_in_local * submap.insertions + pose.translation()) / (submap.insertions + 1);
    ++submap.insertions;
    submap.last_node = node;
  }
  if (submaps_[active_.front()]->insertions >= options_.submaps.scans_per_submap) {
    submaps_[active_.front()]->grid.Finish();
    active_.pop_front();
  }
  last_inserted_ = pose;
  inserted_any_ = true;
}

}  // namespace twintag::mapping
