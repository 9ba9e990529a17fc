#pragma once
// How well one scan lies on another at a given relative pose: the trimmed
// mean distance of scan b's points, placed by a_from_b, to the lines through
// scan a's neighbouring returns (point-to-line, as in Censi's PL-ICP). It
// needs no map, so it can judge any relation between two overlapping scans,
// a benchmark's reference included.

#include <Eigen/Core>
#include <string>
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

ScanAlignment AlignmentResidual(const ScanPoints& a, const ScanPoints& b, const Pose2& a_from_b,
                                const ScanAlignmentOptions& options);

// The relative pose that lays b best on a, by point-to-line Gauss-Newton
// (Huber-weighted at 2 cm) from `initial_a_from_b`: what the two scans alone
// say of their relation.
struct ScanAlignmentFitOptions {
  int max_iterations = 30;
  double huber_m = 0.02;
  double converged_step = 1e-6;  // m and rad.
};
Pose2 FitAlignment(const ScanPoints& a, const ScanPoints& b, const Pose2& initial_a_from_b,
                   const ScanAlignmentOptions& options, const ScanAlignmentFitOptions& fit = {});

}  // namespace twintag::evaluation
