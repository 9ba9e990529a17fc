#pragma once
// LiDAR sensor models over a map: the likelihood field (nav2's
// `likelihood_field`: per beam pz = z_hit exp(-d^2 / 2 sigma^2) + z_rand /
// range_max on the end point's distance d to the nearest obstacle, combined
// as 1 + sum pz^3) and the beam model (ray casting, for comparison), plus the
// scan fit used by the LiDAR agreement gate.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/particle.h"

namespace twintag::localization {

// The beams of one scan that the models use: finite, inside the range limits.
struct ScanBeams {
  std::vector<float> range_m;
  std::vector<float> bearing_in_base;        // Bearing of the beam in base_link.
  std::vector<Eigen::Vector2f> end_in_base;  // End point in base_link.
  Pose2 base_from_laser;
  double range_max_m = 0.0;
  int no_return = 0;  // Beams with no return (inf) among those considered.
};

struct BeamSelection {
  int max_beams = 60;  // Evenly spaced over the scan; <= 0 = all.
  double range_min_m = 0.0;
  double range_max_m = 30.0;
};
// Each beam's bearing in base_link and its cosine and sine, for a laser whose
// geometry does not change: computed once instead of on every scan.
struct BeamDirections {
  std::vector<double> bearing_in_base, cos, sin;
  static BeamDirections Of(const LaserSpec& laser);
};

// `directions` (optional) must be BeamDirections::Of(laser); the beams are the same with or without.
ScanBeams SelectBeams(const Scan& scan, const LaserSpec& laser, const BeamSelection& selection,
                      const BeamDirections* directions = nullptr);

struct LikelihoodFieldParams {
  double z_hit = 0.5;
  double z_rand = 0.5;
  double sigma_hit = 0.2;
};

class LikelihoodFieldModel {
 public:
  LikelihoodFieldModel(const DistanceField* field, const LikelihoodFieldParams& params, double range_max_m);
  // Multiplies every particle's weight by its scan likelihood; returns the
  // sum over particles of the (unnormalized) likelihood times prior weight.
  double Weigh(const ScanBeams& beams, std::vector<Particle>* particles) const;
  double Likelihood(const ScanBeams& beams, const Pose2& map_from_base) const;

 private:
  static constexpr int kLutShift = 4;
  const DistanceField* field_;
  std::vector<float> pz_cubed_;  // By code >> kLutShift.
};

struct BeamModelParams {
  double z_hit = 0.5, z_short = 0.05, z_max = 0.05, z_rand = 0.5;
  double sigma_hit = 0.2, lambda_short = 0.1;
};

class BeamModel {
 public:
  BeamModel(const mapping::OccupancyGrid* grid, const BeamModelParams& params);
  double Weigh(const ScanBeams& beams, std::vector<Particle>* particles) const;
  double Likelihood(const ScanBeams& beams, const Pose2& map_from_base) const;
  // Range along a ray from a map point, to the first occupied cell (or max).
  double CastRay(const Eigen::Vector2d& from_in_map, double bearing_in_map, double range_max_m) const;

 private:
  const mapping::OccupancyGrid* grid_;
  BeamModelParams params_;
};

// Share of the beams with a return whose end point lies within hit_distance
// of an obstacle at map_from_base; 0 with no such beam.
double ScanFit(const DistanceField& field, const ScanBeams& beams, const Pose2& map_from_base,
               double hit_distance_m);

}  // namespace twintag::localization
