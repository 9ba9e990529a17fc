#include "twintag/localization/amcl_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>

#include "twintag/common/errors.h"
#include "twintag/common/files.h"
#include "twintag/localization/motion_model.h"
#include "twintag/localization/sensor_model.h"
#include "twintag/mapping/map_io.h"

namespace twintag::localization {
namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool Fraction(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

MotionNoise MotionModelParams::Noise() const { return {alpha1, alpha2, alpha3, alpha4, alpha5}; }

LikelihoodFieldParams SensorModelParams::LikelihoodField() const { return {z_hit, z_rand, sigma_hit}; }

BeamModelParams SensorModelParams::Beam() const {
  return {z_hit, z_short, z_max, z_rand, sigma_hit, lambda_short};
}

std::string MotionModelParams::Check() const {
  for (double a : {alpha1, alpha2, alpha3, alpha4, alpha5}) {
    if (!NonNegative(a)) return "alpha1..alpha5 must be >= 0";
  }
  if (!(odometry_scale >= 0.9 && odometry_scale <= 1.1)) return "odometry_scale must be in [0.9, 1.1]";
  if (!(odometry_scale_prior_m >= 0.0)) return "odometry_scale_prior_m must be >= 0";
  if (!(odometry_scale_sigma > 0.0 && odometry_scale_sigma < 0.5))
    return "odometry_scale_sigma must be in (0, 0.5)";
  for (double sigma :
       {odometry_along_sigma, odometry_lateral_sigma, odometry_yaw_sigma_per_m, odometry_yaw_sigma_per_rad}) {
    if (!(sigma >= 0.0 && sigma < 1.0)) return "odometry_*_sigma must be in [0, 1)";
  }
  if (odometry_noise_given && !(odometry_along_sigma > 0.0))
    return "odometry_along_sigma must be > 0 when the odometry's noise is given";
  return "";
}

std::string SensorModelParams::Check() const {
  if (!NonNegative(z_hit) || !NonNegative(z_short) || !NonNegative(z_max) || !NonNegative(z_rand)) {
    return "z_hit, z_short, z_max and z_rand must be >= 0";
  }
  if (!(z_hit + z_rand > 0.0)) return "z_hit + z_rand must be > 0";
  if (!Positive(sigma_hit)) return "sigma_hit must be > 0";
  if (!Positive(lambda_short)) return "lambda_short must be > 0";
  if (!Positive(laser_likelihood_max_dist)) return "laser_likelihood_max_dist must be > 0";
  if (!std::isfinite(laser_max_range) || !std::isfinite(laser_min_range))
    return "laser ranges must be finite";
  if (max_beams < 2) return "max_beams must be >= 2";
  return "";
}

std::string FilterParams::Check() const {
  if (min_particles < 1) return "min_particles must be >= 1";
  if (max_particles < min_particles) return "max_particles must be >= min_particles";
  if (!(pf_err > 0.0 && pf_err < 1.0)) return "pf_err must be in (0, 1)";
  if (!Positive(pf_z)) return "pf_z must be > 0";
  if (!NonNegative(update_min_d) || !NonNegative(update_min_a)) return "update_min_d/a must be >= 0";
  if (resample_interval < 1) return "resample_interval must be >= 1";
  if (!NonNegative(initial_cov_xx) || !NonNegative(initial_cov_yy) || !NonNegative(initial_cov_aa)) {
    return "initial_cov_* must be >= 0";
  }
  if (!Fraction(resample_ess_fraction)) return "resample_ess_fraction must be in [0, 1]";
  return "";
}

std::string RecoveryParams::Check() const {
  if (!Fraction(recovery_alpha_slow) || !Fraction(recovery_alpha_fast)) {
    return "recovery_alpha_slow/fast must be in [0, 1]";
  }
  if (!Fraction(lost_fit)) return "lost_fit must be in [0, 1]";
  if (!Positive(lost_var_xy) || !Positive(lost_var_yaw)) return "lost_var_* must be > 0";
  if (!Fraction(lost_cluster_weight) || !Fraction(converged_cluster_weight)) {
    return "lost_cluster_weight and converged_cluster_weight must be in [0, 1]";
  }
  if (lost_fit_scans < 1) return "lost_fit_scans must be >= 1";
  if (!(doubtful_sigma >= 0.0)) return "doubtful_sigma must be >= 0 (0: never doubtful on the sigma)";
  if (!Positive(converged_var_xy) || !Positive(converged_var_yaw)) return "converged_var_* must be > 0";
  return "";
}

std::string TagStartParams::Check() const {
  if (tag_init_particles < 1) return "tag_init_particles must be >= 1";
  if (!NonNegative(tag_init_min_sigma_xy) || !NonNegative(tag_init_min_sigma_yaw)) {
    return "tag_init_min_sigma_* must be >= 0";
  }
  if (!Positive(gate_hit_distance)) return "gate_hit_distance must be > 0";
  if (!Fraction(gate_min_fit) || !Fraction(gate_fit_margin))
    return "gate_min_fit and gate_fit_margin must be in [0, 1]";
  if (!Positive(tag_conflict_distance) || !Positive(tag_conflict_yaw)) return "tag_conflict_* must be > 0";
  return "";
}

std::string RefineParams::Check() const {
  if (!Positive(refine_sigma)) return "refine_sigma must be > 0";
  if (refine_max_beams < 3) return "refine_max_beams must be >= 3";
  if (!Positive(refine_point_sigma)) return "refine_point_sigma must be > 0";
  if (!Positive(degraded_sigma)) return "degraded_sigma must be > 0";
  if (!Positive(refine_constrained_sigma)) return "refine_constrained_sigma must be > 0";
  return "";
}

std::string AmclParams::Check() const {
  for (const std::string& why :
       {filter.Check(), motion.Check(), sensor.Check(), recovery.Check(), tags.Check(), refine.Check()}) {
    if (!why.empty()) return why;
  }
  return "";
}

std::string ApplyMapOdometryCalibration(const std::string& map_yaml, AmclParams* params) {
  MotionModelParams& motion = params->motion;
  if (motion.odometry_scale_given && motion.odometry_noise_given) return "";
  const std::string path =
      (std::filesystem::path(map_yaml).parent_path() / mapping::kOdometryCalibrationFile).string();
  if (!IsRegularFile(path)) return "";
  try {
    const mapping::OdometryCalibration c = mapping::ReadOdometryCalibration(path);
    std::string line;
    char part[256];
    if (!motion.odometry_scale_given) {
      motion.odometry_scale = c.distance_scale;
      motion.odometry_scale_prior_m = c.calibrated_travel_m;
      std::snprintf(part, sizeof(part), "odometry distance scale %.4f from %s (learnt over %.0f m)",
                    c.distance_scale, path.c_str(), c.calibrated_travel_m);
      line = part;
      // The scale's error, as far as the drive's own noise lets it be known.
      if (c.noise.known() && c.calibrated_travel_m > 0.0)
        motion.odometry_scale_sigma =
            std::clamp(c.noise.along_per_sqrt_m / std::sqrt(c.calibrated_travel_m), 1e-4, 0.49);
    }
    if (!motion.odometry_noise_given && c.noise.known()) {
      motion.odometry_along_sigma = c.noise.along_per_sqrt_m;
      motion.odometry_lateral_sigma = c.noise.lateral_per_sqrt_m;
      motion.odometry_yaw_sigma_per_m = c.noise.yaw_per_sqrt_m;
      motion.odometry_yaw_sigma_per_rad = c.noise.yaw_per_sqrt_rad;
      std::snprintf(part, sizeof(part),
                    "%sits noise (%.4f m along, %.4f m sideways, %.4f rad per sqrt m, %.4f rad per sqrt rad)",
                    line.empty() ? ("odometry noise from " + path + ": ").c_str() : "; ",
                    c.noise.along_per_sqrt_m, c.noise.lateral_per_sqrt_m, c.noise.yaw_per_sqrt_m,
                    c.noise.yaw_per_sqrt_rad);
      line += part;
    }
    return line;
  } catch (const InputError& e) {
    return std::string("ignored (the odometry scale stays 1): ") + e.what();
  }
}

}  // namespace twintag::localization
