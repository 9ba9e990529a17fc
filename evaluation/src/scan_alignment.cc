#include "twintag/evaluation/scan_alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace twintag::evaluation {

std::string ScanAlignmentOptions::Check() const {
  if (!(max_range_m > 0.0)) return "max_range_m must be > 0";
  if (!(max_pair_distance_m > 0.0)) return "max_pair_distance_m must be > 0";
  if (!(max_line_gap_m > 0.0)) return "max_line_gap_m must be > 0";
  if (!(trim_fraction > 0.0 && trim_fraction <= 1.0)) return "trim_fraction must be in (0, 1]";
  if (min_pairs < 2) return "min_pairs must be >= 2";
  return "";
}

ScanPoints ScanPointsInBase(const Scan& scan, const LaserSpec& laser, const ScanAlignmentOptions& options) {
  ScanPoints out;
  const double min_range = std::max(laser.range_min_m, 1e-3);
  for (int i = 0; i < static_cast<int>(scan.ranges_m.size()); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < min_range || r > options.max_range_m) continue;
    const double bearing = laser.BearingOf(i);
    out.points_in_base.push_back(laser.base_from_laser *
                                 Eigen::Vector2d(r * std::cos(bearing), r * std::sin(bearing)));
    out.beams.push_back(i);
  }
  return out;
}

namespace {

uint64_t Key(const Eigen::Vector2i& c) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(c.x())) << 32) | static_cast<uint32_t>(c.y());
}

// The unit normal of the line through point i of a and its beam neighbours
// (both if both are near, else the near one); zero where it has none.
Eigen::Vector2d LineNormal(const ScanPoints& a, int i, double max_gap) {
  const auto& p = a.points_in_base;
  const int n = static_cast<int>(p.size());
  const auto near = [&](int j) {
    return j >= 0 && j < n && std::abs(a.beams[j] - a.beams[i]) <= 2 && (p[j] - p[i]).norm() <= max_gap;
  };
  const bool prev = near(i - 1), next = near(i + 1);
  if (!prev && !next) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d tangent = (next ? p[i + 1] : p[i]) - (prev ? p[i - 1] : p[i]);
  if (tangent.norm() < 1e-6) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(-tangent.y(), tangent.x()).normalized();
}

}  // namespace

AlignmentTarget::AlignmentTarget(ScanPoints a, const ScanAlignmentOptions& options)
    : a_(std::move(a)), options_(options) {
  for (int i = 0; i < static_cast<int>(a_.points_in_base.size()); ++i) {
    if (Hashable(a_.points_in_base[i])) cells_[Key(Cell(a_.points_in_base[i]))].push_back(i);
    normals_.push_back(LineNormal(a_, i, options_.max_line_gap_m));
  }
}

// Far off any cell (a wild relation, a diverged fit) has no neighbour, and no
// cell index that overflows an int.
bool AlignmentTarget::Hashable(const Eigen::Vector2d& p) const {
  constexpr double kMaxCoordinateCells = 1e8;
  return p.allFinite() && (p.array().abs() / options_.max_pair_distance_m <= kMaxCoordinateCells).all();
}

Eigen::Vector2i AlignmentTarget::Cell(const Eigen::Vector2d& p) const {
  const double cell = options_.max_pair_distance_m;
  return {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell))};
}

// The nearest point within the pairing distance: 9 cells to look in.
int AlignmentTarget::Nearest(const Eigen::Vector2d& p) const {
  if (!Hashable(p)) return -1;
  const Eigen::Vector2i c = Cell(p);
  int best = -1;
  double best_sq = options_.max_pair_distance_m * options_.max_pair_distance_m;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      const auto it = cells_.find(Key(c + Eigen::Vector2i(dx, dy)));
      if (it == cells_.end()) continue;
      for (int i : it->second) {
        const double d_sq = (a_.points_in_base[i] - p).squaredNorm();
        if (d_sq < best_sq) best_sq = d_sq, best = i;
      }
    }
  }
  return best;
}

std::vector<std::pair<int, int>> AlignmentTarget::PairWithLines(const ScanPoints& b,
                                                                const Pose2& a_from_b) const {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(b.points_in_base.size());
  for (int i = 0; i < static_cast<int>(b.points_in_base.size()); ++i) {
    const int nearest = Nearest(a_from_b * b.points_in_base[i]);
    if (nearest >= 0 && !normals_[nearest].isZero()) pairs.emplace_back(i, nearest);
  }
  return pairs;
}

ScanAlignment AlignmentTarget::Residual(const ScanPoints& b, const Pose2& a_from_b) const {
  std::vector<double> distances;
  for (const auto& [in_b, in_a] : PairWithLines(b, a_from_b)) {
    distances.push_back(
        std::abs(normals_[in_a].dot(a_from_b * b.points_in_base[in_b] - a_.points_in_base[in_a])));
  }
  ScanAlignment out;
  out.pairs = static_cast<int>(distances.size());
  if (distances.empty()) return out;
  const size_t kept = std::max<size_t>(1, static_cast<size_t>(options_.trim_fraction * distances.size()));
  std::nth_element(distances.begin(), distances.begin() + (kept - 1), distances.end());
  double sum = 0.0;
  for (size_t i = 0; i < kept; ++i) sum += distances[i];
  out.trimmed_mean_m = sum / static_cast<double>(kept);
  return out;
}

Pose2 AlignmentTarget::Fit(const ScanPoints& b, const Pose2& initial_a_from_b,
                           const ScanAlignmentFitOptions& fit) const {
  Pose2 a_from_b = initial_a_from_b;
  for (int iteration = 0; iteration < fit.max_iterations; ++iteration) {
    const std::vector<std::pair<int, int>> pairs = PairWithLines(b, a_from_b);
    if (static_cast<int>(pairs.size()) < options_.min_pairs) break;
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    const Eigen::Matrix2d rotation = a_from_b.rotation();
    for (const auto& [in_b, in_a] : pairs) {
      const Eigen::Vector2d& point_in_b = b.points_in_base[in_b];
      const Eigen::Vector2d& normal = normals_[in_a];
      const double error = normal.dot(a_from_b * point_in_b - a_.points_in_base[in_a]);
      const double weight = std::abs(error) <= fit.huber_m ? 1.0 : fit.huber_m / std::abs(error);
      const Eigen::Vector2d d_point_d_yaw = rotation * Eigen::Vector2d(-point_in_b.y(), point_in_b.x());
      const Eigen::Vector3d jacobian(normal.x(), normal.y(), normal.dot(d_point_d_yaw));
      hessian += weight * jacobian * jacobian.transpose();
      gradient += weight * error * jacobian;
    }
    const Eigen::Vector3d step = -hessian.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    a_from_b = Pose2(a_from_b.x + step.x(), a_from_b.y + step.y(), NormalizeAngle(a_from_b.yaw + step.z()));
    if (step.norm() < fit.converged_step) break;
  }
  return a_from_b;
}

}  // namespace twintag::evaluation
