#pragma once
// Particles and the statistics read from a particle set.

#include <Eigen/Core>
#include <vector>

#include "twintag/common/angles.h"
#include "twintag/common/pose2.h"

namespace twintag::localization {

struct Particle {
  Pose2 map_from_base;
  double weight = 0.0;
};

// Weighted mean (circular for yaw) and spread of a set of particles.
struct ParticleSpread {
  Pose2 mean;
  double var_x = 0.0;
  double var_y = 0.0;
  double var_yaw = 0.0;  // Wrapped-normal variance, -2 ln |mean of e^{i yaw}|.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
ParticleSpread ComputeSpread(const std::vector<Particle>& particles);

// Histogram bins (nav2: 0.5 m, 0.5 m, 10 deg); yaw bins wrap at +-pi so a
// cloud straddling the wrap is one bin set, not two.
struct BinSize {
  double xy_m = 0.5;
  double yaw_rad = RadFromDeg(10.0);
};
// Packed bin key of a pose.
long long BinKey(const Pose2& pose, const BinSize& bins);

struct Cluster {
  double weight = 0.0;
  int count = 0;
  ParticleSpread spread;
};
// Clusters of particles in 26-connected occupied bins (yaw wrapping); sorted
// by weight, heaviest first.
std::vector<Cluster> FindClusters(const std::vector<Particle>& particles, const BinSize& bins);

// Low-variance (systematic) resampling: `count` indices from one offset
// u in [0, 1); weights must sum to 1. O(N + count). Particle i is drawn
// floor or ceil of count * w_i times, and exactly that many on average over u.
std::vector<size_t> SystematicResample(const std::vector<Particle>& particles, int count, double u);

// KLD-sampling bound (Fox 2003) on the sample count for k occupied bins,
// with nav2's convention of using pf_z directly as the normal quantile.
int KldSampleCount(int occupied_bins, double pf_err, double pf_z);

}  // namespace twintag::localization
