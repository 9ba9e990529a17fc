#pragma once
// Grid-based AMCL (Thrun, Burgard & Fox 2005; Fox 2003 for KLD sampling):
// a particle set moved by an odometry motion model, weighed by a LiDAR
// sensor model, resampled with O(N) low-variance (systematic) resampling when
// the effective sample size is low, its size set by KLD sampling, with random
// injection driven by the short/long-term average of the unnormalized
// measurement likelihood. Every random draw uses the generator passed in.

#include <Eigen/Core>
#include <memory>
#include <random>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/motion_model.h"
#include "twintag/localization/particle.h"
#include "twintag/localization/sensor_model.h"

namespace twintag::localization {

struct CorrectionSummary {
  double mean_likelihood = 0.0;  // Sum of prior weight x likelihood (weights sum to 1).
  double w_slow = 0.0;
  double w_fast = 0.0;
  double effective_sample_size = 0.0;
  bool resampled = false;
  int injected = 0;   // Random particles drawn in this resampling.
  int particles = 0;  // After resampling.
  int occupied_bins = 0;
};

class ParticleFilter {
 public:
  // The grid and field must outlive the filter.
  // The motion model is params.motion.robot_model_type's.
  ParticleFilter(const AmclParams& params, const mapping::OccupancyGrid* grid, const DistanceField* field,
                 double laser_range_max_m);
  ~ParticleFilter();

  void InitGaussian(const Pose2& mean, const Eigen::Matrix3d& covariance, int count, std::mt19937_64* rng);
  // Uniform over the map's free cells, uniform yaw. Throws JobError with no free cell.
  void InitUniform(int count, std::mt19937_64* rng);

  void Predict(const Pose2& odom_from_base_before, const Pose2& odom_from_base_after, std::mt19937_64* rng);
  CorrectionSummary Correct(const ScanBeams& beams, std::mt19937_64* rng);
  // Weighs the particles by a Gaussian pose measurement (a tag fix taken at
  // the particles' time), resampling when the effective sample size is low.
  void FusePose(const Pose2& map_from_base, const Eigen::Matrix3d& covariance, std::mt19937_64* rng);

  // Best cluster (heaviest) and the spread of the whole set.
  std::vector<Cluster> Clusters() const;
  ParticleSpread Spread() const { return ComputeSpread(particles_); }
  const std::vector<Particle>& particles() const { return particles_; }
  bool empty() const { return particles_.empty(); }
  void Clear();
  const AmclParams& params() const { return params_; }
  const MotionModel& motion() const { return *motion_; }
  // KLD's lower bound; a tag start-up keeps its small cloud small.
  void set_min_particles(int count) { min_particles_ = count; }

 private:
  void Resample(double inject_probability, CorrectionSummary* summary, std::mt19937_64* rng);
  Pose2 RandomFreePose(std::mt19937_64* rng);

  AmclParams params_;
  const mapping::OccupancyGrid* grid_;
  std::unique_ptr<MotionModel> motion_;
  std::unique_ptr<LikelihoodFieldModel> likelihood_field_;
  std::unique_ptr<BeamModel> beam_model_;
  std::vector<Particle> particles_;
  std::vector<Particle> scratch_;
  std::vector<uint32_t> free_cells_;  // Built on first use.
  BinSize bins_;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  long long corrections_ = 0;
  int min_particles_ = 1;
};

}  // namespace twintag::localization
