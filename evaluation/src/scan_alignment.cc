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

// Scan a's points hashed into square cells of the pairing distance, so a
// nearest-point query looks at 9 cells.
class PointHash {
 public:
  PointHash(const std::vector<Eigen::Vector2d>& points, double cell) : points_(points), cell_(cell) {
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      if (Hashable(points[i])) cells_[Key(Cell(points[i]))].push_back(i);
    }
  }

  // Index of the nearest point within max_distance, or -1.
  int Nearest(const Eigen::Vector2d& p, double max_distance) const {
    if (!Hashable(p)) return -1;
    const Eigen::Vector2i c = Cell(p);
    int best = -1;
    double best_sq = max_distance * max_distance;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(Key(c + Eigen::Vector2i(dx, dy)));
        if (it == cells_.end()) continue;
        for (int i : it->second) {
          const double d_sq = (points_[i] - p).squaredNorm();
          if (d_sq < best_sq) best_sq = d_sq, best = i;
        }
      }
    }
    return best;
  }

 private:
  // Far off any cell (a wild relation, a diverged fit) has no neighbour, and
  // no cell index that overflows an int.
  bool Hashable(const Eigen::Vector2d& p) const {
    constexpr double kMaxCoordinateCells = 1e8;
    return p.allFinite() && (p.array().abs() / cell_ <= kMaxCoordinateCells).all();
  }
  Eigen::Vector2i Cell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_))};
  }
  static uint64_t Key(const Eigen::Vector2i& c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.x())) << 32) | static_cast<uint32_t>(c.y());
  }

  const std::vector<Eigen::Vector2d>& points_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

// The unit normal of the line through point i of a and its beam neighbours
// (both if both are near, else the near one); false where it has none.
bool LineNormal(const ScanPoints& a, int i, double max_gap, Eigen::Vector2d* normal) {
  const auto& p = a.points_in_base;
  const int n = static_cast<int>(p.size());
  const auto near = [&](int j) {
    return j >= 0 && j < n && std::abs(a.beams[j] - a.beams[i]) <= 2 && (p[j] - p[i]).norm() <= max_gap;
  };
  const bool prev = near(i - 1), next = near(i + 1);
  if (!prev && !next) return false;
  const Eigen::Vector2d tangent = (next ? p[i + 1] : p[i]) - (prev ? p[i - 1] : p[i]);
  if (tangent.norm() < 1e-6) return false;
  *normal = Eigen::Vector2d(-tangent.y(), tangent.x()).normalized();
  return true;
}

// Each point of b (by index) paired with a line of a: its point and normal.
struct LinePair {
  int b_index;
  Eigen::Vector2d point_in_a, normal;
};

std::vector<LinePair> PairWithLines(const ScanPoints& a, const PointHash& hash, const ScanPoints& b,
                                    const Pose2& a_from_b, const ScanAlignmentOptions& options) {
  std::vector<LinePair> pairs;
  pairs.reserve(b.points_in_base.size());
  for (int i = 0; i < static_cast<int>(b.points_in_base.size()); ++i) {
    const int nearest = hash.Nearest(a_from_b * b.points_in_base[i], options.max_pair_distance_m);
    Eigen::Vector2d normal;
    if (nearest < 0 || !LineNormal(a, nearest, options.max_line_gap_m, &normal)) continue;
    pairs.push_back({i, a.points_in_base[nearest], normal});
  }
  return pairs;
}

}  // namespace

ScanAlignment AlignmentResidual(const ScanPoints& a, const ScanPoints& b, const Pose2& a_from_b,
                                const ScanAlignmentOptions& options) {
  const PointHash hash(a.points_in_base, options.max_pair_distance_m);
  std::vector<double> distances;
  for (const LinePair& p : PairWithLines(a, hash, b, a_from_b, options)) {
    distances.push_back(std::abs(p.normal.dot(a_from_b * b.points_in_base[p.b_index] - p.point_in_a)));
  }
  ScanAlignment out;
  out.pairs = static_cast<int>(distances.size());
  if (distances.empty()) return out;
  const size_t kept = std::max<size_t>(1, static_cast<size_t>(options.trim_fraction * distances.size()));
  std::nth_element(distances.begin(), distances.begin() + (kept - 1), distances.end());
  double sum = 0.0;
  for (size_t i = 0; i < kept; ++i) sum += distances[i];
  out.trimmed_mean_m = sum / static_cast<double>(kept);
  return out;
}

Pose2 FitAlignment(const ScanPoints& a, const ScanPoints& b, const Pose2& initial_a_from_b,
                   const ScanAlignmentOptions& options, const ScanAlignmentFitOptions& fit) {
  const PointHash hash(a.points_in_base, options.max_pair_distance_m);
  Pose2 a_from_b = initial_a_from_b;
  for (int iteration = 0; iteration < fit.max_iterations; ++iteration) {
    const std::vector<LinePair> pairs = PairWithLines(a, hash, b, a_from_b, options);
    if (static_cast<int>(pairs.size()) < options.min_pairs) break;
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    const Eigen::Matrix2d rotation = a_from_b.rotation();
    for (const LinePair& p : pairs) {
      const Eigen::Vector2d point_in_b = b.points_in_base[p.b_index];
      const double error = p.normal.dot(a_from_b * point_in_b - p.point_in_a);
      const double weight = std::abs(error) <= fit.huber_m ? 1.0 : fit.huber_m / std::abs(error);
      const Eigen::Vector2d d_point_d_yaw = rotation * Eigen::Vector2d(-point_in_b.y(), point_in_b.x());
      const Eigen::Vector3d jacobian(p.normal.x(), p.normal.y(), p.normal.dot(d_point_d_yaw));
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
