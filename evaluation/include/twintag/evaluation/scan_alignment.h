#pragma once
// How well one scan lies on another at a given relative pose: the trimmed
// mean distance of scan b's points, placed by a_from_b, to the lines through
// scan a's neighbouring returns (point-to-line, as in Censi's PL-ICP). It
// needs no map, so it can judge any relation between two overlapping scans,
// a benchmark's reference included.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/pose2.h"

namespace twintag::evaluation {

struct ScanAlignmentOptions {
  double max_range_m = 20.0;         // Farther returns are too sparse to draw lines through.
  double max_pair_distance_m = 0.2;  // A point farther from every point of scan a is unpaired.
  double max_line_gap_m = 0.3;       // Beam neighbours farther apart do not make a line.
  double trim_fraction = 0.8;        // The mean is over the closest this fraction of the pairs...
  int min_pairs = 30;                // ...of at least this many.

  std::string Check() const;  // Empty if valid.
};

// A scan's returns in the base frame, in beam order (the lines join neighbours).
struct ScanPoints {
  std::vector<Eigen::Vector2d> points_in_base;
  std::vector<int> beams;
};
ScanPoints ScanPointsInBase(const Scan& scan, const LaserSpec& laser, const ScanAlignmentOptions& options);

struct ScanAlignment {
  int pairs = 0;                // Points of b with a line of a near them.
  double trimmed_mean_m = 0.0;  // Valid when pairs >= options.min_pairs.
  bool Valid(const ScanAlignmentOptions& options) const { return pairs >= options.min_pairs; }
};

// Fitting b onto a (AlignmentTarget::Fit): point-to-line Gauss-Newton,
// Huber-weighted at huber_m.
struct ScanAlignmentFitOptions {
  int max_iterations = 30;
  double huber_m = 0.02;
  double converged_step = 1e-6;  // m and rad.
};

// Scan a made ready to lay other scans on, once: its points hashed into cells
// of the pairing distance, and the normal of its line at each point.
class AlignmentTarget {
 public:
  AlignmentTarget(ScanPoints a, const ScanAlignmentOptions& options);

  const ScanPoints& points() const { return a_; }
  ScanAlignment Residual(const ScanPoints& b, const Pose2& a_from_b) const;
  // The relative pose that lays b best on a, from `initial_a_from_b`: what
  // the two scans alone say of their relation.
  Pose2 Fit(const ScanPoints& b, const Pose2& initial_a_from_b,
            const ScanAlignmentFitOptions& fit = {}) const;

 private:
  // (index in b, index in a) for every point of b with a line of a near it.
  std::vector<std::pair<int, int>> PairWithLines(const ScanPoints& b, const Pose2& a_from_b) const;
  int Nearest(const Eigen::Vector2d& p) const;  // Index in a, or -1.
  bool Hashable(const Eigen::Vector2d& p) const;
  Eigen::Vector2i Cell(const Eigen::Vector2d& p) const;

  ScanPoints a_;
  ScanAlignmentOptions options_;
  std::unordered_map<uint64_t, std::vector<int>> cells_;
  std::vector<Eigen::Vector2d> normals_;  // Zero where the point has no line.
};

}  // namespace twintag::evaluation
