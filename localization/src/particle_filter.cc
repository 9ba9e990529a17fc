#include "twintag/localization/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "twintag/common/angles.h"
#include "twintag/common/errors.h"

namespace twintag::localization {

ParticleFilter::ParticleFilter(const AmclParams& params, const mapping::OccupancyGrid* grid,
                               const DistanceField* field, double laser_range_max_m)
    : params_(params), grid_(grid), min_particles_(params.filter.min_particles) {
  const MotionNoise noise = params.motion.Noise();
  if (params.motion.robot_model_type == RobotModelType::kOmni) {
    motion_ = std::make_unique<OmniMotionModel>(noise);
  } else {
    motion_ = std::make_unique<DiffDriveMotionModel>(noise);
  }
  if (params.sensor.laser_model_type == LaserModelType::kBeam) {
    beam_model_ = std::make_unique<BeamModel>(grid, params.sensor.Beam());
  } else {
    likelihood_field_ =
        std::make_unique<LikelihoodFieldModel>(field, params.sensor.LikelihoodField(), laser_range_max_m);
  }
}

ParticleFilter::~ParticleFilter() = default;

void ParticleFilter::Clear() {
  particles_.clear();
  w_slow_ = w_fast_ = 0.0;
}

void ParticleFilter::InitGaussian(const Pose2& mean, const Eigen::Matrix3d& covariance, int count,
                                  std::mt19937_64* rng) {
  Clear();
  // Cholesky of a symmetric PSD matrix; a tiny jitter keeps LLT defined.
  const Eigen::Matrix3d sym =
      0.5 * (covariance + covariance.transpose()) + 1e-12 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d l = sym.llt().matrixL();
  std::normal_distribution<double> normal(0.0, 1.0);
  particles_.resize(count);
  for (Particle& p : particles_) {
    const Eigen::Vector3d z(normal(*rng), normal(*rng), normal(*rng));
    const Eigen::Vector3d d = l * z;
    p.map_from_base = Pose2(mean.x + d.x(), mean.y + d.y(), NormalizeAngle(mean.yaw + d.z()));
    p.weight = 1.0 / count;
  }
}

Pose2 ParticleFilter::RandomFreePose(std::mt19937_64* rng) {
  if (free_cells_.empty()) {
    for (int r = 0; r < grid_->height(); ++r) {
      for (int c = 0; c < grid_->width(); ++c) {
        if (grid_->IsFree(c, r)) free_cells_.push_back(static_cast<uint32_t>(r) * grid_->width() + c);
      }
    }
    if (free_cells_.empty()) throw JobError("the map has no free cell to place particles in");
  }
  std::uniform_int_distribution<size_t> pick(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const uint32_t index = free_cells_[pick(*rng)];
  const int col = static_cast<int>(index % grid_->width());
  const int row = static_cast<int>(index / grid_->width());
  const double res = grid_->resolution();
  const Eigen::Vector2d in_grid((col + unit(*rng)) * res, (row + unit(*rng)) * res);
  const Eigen::Vector2d in_map = grid_->origin() * in_grid;
  return Pose2(in_map.x(), in_map.y(), NormalizeAngle((unit(*rng) * 2.0 - 1.0) * kPi));
}

void ParticleFilter::InitUniform(int count, std::mt19937_64* rng) {
  Clear();
  particles_.resize(count);
  for (Particle& p : particles_) {
    p.map_from_base = RandomFreePose(rng);
    p.weight = 1.0 / count;
  }
}

void ParticleFilter::Predict(const Pose2& before, const Pose2& after, std::mt19937_64* rng) {
  motion_->Sample(before, after, &particles_, rng);
}

CorrectionSummary ParticleFilter::Correct(const ScanBeams& beams, std::mt19937_64* rng) {
  CorrectionSummary summary;
  if (particles_.empty()) return summary;
  const double total = likelihood_field_ ? likelihood_field_->Weigh(beams, &particles_)
                                         : beam_model_->Weigh(beams, &particles_);
  double sum = 0.0;
  for (const Particle& p : particles_) sum += p.weight;
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    for (Particle& p : particles_) p.weight = 1.0 / particles_.size();
  } else {
    for (Particle& p : particles_) p.weight /= sum;
  }
  // Prior weights sum to one, so `total` is the expected likelihood: unlike
  // nav2's total / N it does not change when KLD changes N.
  summary.mean_likelihood = total;
  if (params_.recovery.recovery_alpha_slow > 0.0) {
    w_slow_ = w_slow_ == 0.0 ? total : w_slow_ + params_.recovery.recovery_alpha_slow * (total - w_slow_);
  }
  if (params_.recovery.recovery_alpha_fast > 0.0) {
    w_fast_ = w_fast_ == 0.0 ? total : w_fast_ + params_.recovery.recovery_alpha_fast * (total - w_fast_);
  }
  summary.w_slow = w_slow_;
  summary.w_fast = w_fast_;
  double sum_sq = 0.0;
  for (const Particle& p : particles_) sum_sq += p.weight * p.weight;
  summary.effective_sample_size = sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
  ++corrections_;
  const bool interval_due = corrections_ % params_.filter.resample_interval == 0;
  const bool ess_low =
      summary.effective_sample_size < params_.filter.resample_ess_fraction * particles_.size() ||
      params_.filter.resample_ess_fraction >= 1.0;
  const double inject = w_slow_ > 0.0 ? std::max(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
  if (interval_due && (ess_low || inject > 0.0)) {
    Resample(inject, &summary, rng);
  }
  summary.particles = static_cast<int>(particles_.size());
  return summary;
}

void ParticleFilter::Resample(double inject_probability, CorrectionSummary* summary, std::mt19937_64* rng) {
  const size_t n = particles_.size();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Pass 1: the bins a systematic resample of the current size would occupy
  // give KLD's k; pass 2 draws the new size. Both are O(N).
  std::unordered_set<long long> bins;
  bins.reserve(n * 2);
  for (size_t i : SystematicResample(particles_, static_cast<int>(n), unit(*rng))) {
    bins.insert(BinKey(particles_[i].map_from_base, bins_));
  }
  summary->occupied_bins = static_cast<int>(bins.size());
  const int target =
      std::clamp(KldSampleCount(summary->occupied_bins, params_.filter.pf_err, params_.filter.pf_z),
                 std::min(min_particles_, params_.filter.max_particles), params_.filter.max_particles);
  int injected = 0;
  if (inject_probability > 0.0) {
    injected = std::binomial_distribution<int>(target, std::min(1.0, inject_probability))(*rng);
  }
  const int drawn = target - injected;
  scratch_.clear();
  scratch_.reserve(target);
  for (size_t i : SystematicResample(particles_, drawn, unit(*rng))) {
    scratch_.push_back({particles_[i].map_from_base, 1.0 / target});
  }
  for (int j = 0; j < injected; ++j) scratch_.push_back({RandomFreePose(rng), 1.0 / target});
  particles_.swap(scratch_);
  // Injected particles reset the averages, as in nav2, so one bad scan does
  // not keep injecting.
  if (injected > 0) w_slow_ = w_fast_ = 0.0;
  summary->resampled = true;
  summary->injected = injected;
}

void ParticleFilter::FusePose(const Pose2& mean, const Eigen::Matrix3d& covariance, std::mt19937_64* rng) {
  if (particles_.empty()) return;
  const Eigen::Matrix3d information = (0.5 * (covariance + covariance.transpose())).inverse();
  double sum = 0.0;
  for (Particle& p : particles_) {
    const Eigen::Vector3d d(p.map_from_base.x - mean.x, p.map_from_base.y - mean.y,
                            NormalizeAngle(p.map_from_base.yaw - mean.yaw));
    p.weight *= std::exp(-0.5 * std::min(d.dot(information * d), 700.0));
    sum += p.weight;
  }
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    // The measurement is far from every particle: leave the set as it was
    // (the caller decides whether that is a kidnap).
    for (Particle& p : particles_) p.weight = 1.0 / particles_.size();
    return;
  }
  double sum_sq = 0.0;
  for (Particle& p : particles_) {
    p.weight /= sum;
    sum_sq += p.weight * p.weight;
  }
  if (1.0 / sum_sq < params_.filter.resample_ess_fraction * particles_.size() ||
      params_.filter.resample_ess_fraction >= 1.0) {
    CorrectionSummary ignored;
    Resample(0.0, &ignored, rng);
  }
}

std::vector<Cluster> ParticleFilter::Clusters() const { return FindClusters(particles_, bins_); }

}  // namespace twintag::localization
