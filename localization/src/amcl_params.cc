#include "twintag/localization/amcl_params.h"

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>

#include "twintag/common/config.h"

namespace twintag::localization {
namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
bool Fraction(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

std::string AmclParams::Check() const {
  if (min_particles < 1) return "min_particles must be >= 1";
  if (max_particles < min_particles) return "max_particles must be >= min_particles";
  if (!(pf_err > 0.0 && pf_err < 1.0)) return "pf_err must be in (0, 1)";
  if (!Positive(pf_z)) return "pf_z must be > 0";
  for (double a : {alpha1, alpha2, alpha3, alpha4, alpha5}) {
    if (!NonNegative(a)) return "alpha1..alpha5 must be >= 0";
  }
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
  if (!NonNegative(update_min_d) || !NonNegative(update_min_a)) return "update_min_d/a must be >= 0";
  if (resample_interval < 1) return "resample_interval must be >= 1";
  if (!Fraction(recovery_alpha_slow) || !Fraction(recovery_alpha_fast)) {
    return "recovery_alpha_slow/fast must be in [0, 1]";
  }
  if (!NonNegative(initial_cov_xx) || !NonNegative(initial_cov_yy) || !NonNegative(initial_cov_aa)) {
    return "initial_cov_* must be >= 0";
  }
  if (!Fraction(resample_ess_fraction)) return "resample_ess_fraction must be in [0, 1]";
  if (tag_init_particles < 1) return "tag_init_particles must be >= 1";
  if (!NonNegative(tag_init_min_sigma_xy) || !NonNegative(tag_init_min_sigma_yaw)) {
    return "tag_init_min_sigma_* must be >= 0";
  }
  if (!Positive(gate_hit_distance)) return "gate_hit_distance must be > 0";
  if (!Fraction(gate_min_fit) || !Fraction(lost_fit) || !Fraction(gate_fit_margin)) {
    return "gate_min_fit, lost_fit and gate_fit_margin must be in [0, 1]";
  }
  if (!Positive(tag_conflict_distance) || !Positive(tag_conflict_yaw)) return "tag_conflict_* must be > 0";
  if (!Positive(lost_var_xy) || !Positive(lost_var_yaw)) return "lost_var_* must be > 0";
  if (!Fraction(lost_cluster_weight) || !Fraction(converged_cluster_weight)) {
    return "lost_cluster_weight and converged_cluster_weight must be in [0, 1]";
  }
  if (!Positive(refine_sigma)) return "refine_sigma must be > 0";
  if (refine_max_beams < 3) return "refine_max_beams must be >= 3";
  if (lost_fit_scans < 1) return "lost_fit_scans must be >= 1";
  if (!Positive(converged_var_xy) || !Positive(converged_var_yaw)) return "converged_var_* must be > 0";
  return "";
}

AmclParams ReadAmclParams(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  if (!root.IsMap()) root.Fail("", "expected a map of AMCL parameters");
  ConfigNode params = root;
  if (root.Has("amcl")) {
    const ConfigNode amcl = root.Child("amcl");
    params = amcl.Child("ros__parameters");
    amcl.CheckAllKeysUsed();
    root.CheckAllKeysUsed();
  }
  AmclParams p;
  p.min_particles = params.GetInt("min_particles", p.min_particles);
  p.max_particles = params.GetInt("max_particles", p.max_particles);
  p.pf_err = params.GetDouble("pf_err", p.pf_err);
  p.pf_z = params.GetDouble("pf_z", p.pf_z);
  p.alpha1 = params.GetDouble("alpha1", p.alpha1);
  p.alpha2 = params.GetDouble("alpha2", p.alpha2);
  p.alpha3 = params.GetDouble("alpha3", p.alpha3);
  p.alpha4 = params.GetDouble("alpha4", p.alpha4);
  p.alpha5 = params.GetDouble("alpha5", p.alpha5);
  const std::string laser_model = params.GetString("laser_model_type", "likelihood_field");
  if (laser_model == "likelihood_field") {
    p.laser_model_type = LaserModelType::kLikelihoodField;
  } else if (laser_model == "beam") {
    p.laser_model_type = LaserModelType::kBeam;
  } else {
    params.Fail("laser_model_type", "'" + laser_model + "' is not supported (likelihood_field or beam)");
  }
  p.z_hit = params.GetDouble("z_hit", p.z_hit);
  p.z_short = params.GetDouble("z_short", p.z_short);
  p.z_max = params.GetDouble("z_max", p.z_max);
  p.z_rand = params.GetDouble("z_rand", p.z_rand);
  p.sigma_hit = params.GetDouble("sigma_hit", p.sigma_hit);
  p.lambda_short = params.GetDouble("lambda_short", p.lambda_short);
  p.laser_likelihood_max_dist = params.GetDouble("laser_likelihood_max_dist", p.laser_likelihood_max_dist);
  p.laser_max_range = params.GetDouble("laser_max_range", p.laser_max_range);
  p.laser_min_range = params.GetDouble("laser_min_range", p.laser_min_range);
  p.max_beams = params.GetInt("max_beams", p.max_beams);
  p.update_min_d = params.GetDouble("update_min_d", p.update_min_d);
  p.update_min_a = params.GetDouble("update_min_a", p.update_min_a);
  p.resample_interval = params.GetInt("resample_interval", p.resample_interval);
  p.recovery_alpha_slow = params.GetDouble("recovery_alpha_slow", p.recovery_alpha_slow);
  p.recovery_alpha_fast = params.GetDouble("recovery_alpha_fast", p.recovery_alpha_fast);
  p.robot_model_type_given = params.Has("robot_model_type");
  const std::string robot_model = params.GetString("robot_model_type", "nav2_amcl::DifferentialMotionModel");
  if (robot_model == "nav2_amcl::DifferentialMotionModel" || robot_model == "differential") {
    p.robot_model_type = RobotModelType::kDifferential;
  } else if (robot_model == "nav2_amcl::OmniMotionModel" || robot_model == "omnidirectional") {
    p.robot_model_type = RobotModelType::kOmni;
  } else {
    params.Fail("robot_model_type", "'" + robot_model +
                                        "' is not supported (nav2_amcl::DifferentialMotionModel or "
                                        "nav2_amcl::OmniMotionModel)");
  }
  p.initial_cov_xx = params.GetDouble("initial_cov_xx", p.initial_cov_xx);
  p.initial_cov_yy = params.GetDouble("initial_cov_yy", p.initial_cov_yy);
  p.initial_cov_aa = params.GetDouble("initial_cov_aa", p.initial_cov_aa);
  if (params.Has("do_beamskip") && params.GetBool("do_beamskip")) {
    params.Fail("do_beamskip", "beam skipping is not supported; set it to false");
  }
  // ROS plumbing with no meaning offline.
  for (const char* key : {"base_frame_id", "odom_frame_id", "global_frame_id", "scan_topic", "map_topic",
                          "tf_broadcast", "transform_tolerance", "save_pose_rate", "set_initial_pose",
                          "initial_pose", "always_reset_initial_pose", "first_map_only", "use_sim_time",
                          "do_beamskip", "beam_skip_distance", "beam_skip_error_threshold",
                          "beam_skip_threshold", "bond_disable_heartbeat_timeout", "introspection_mode"}) {
    params.MarkUsed(key);
  }
  if (const auto ours = params.OptionalChild("twintag")) {
    p.resample_ess_fraction = ours->GetDouble("resample_ess_fraction", p.resample_ess_fraction);
    p.tag_init_particles = ours->GetInt("tag_init_particles", p.tag_init_particles);
    p.tag_init_min_sigma_xy = ours->GetDouble("tag_init_min_sigma_xy", p.tag_init_min_sigma_xy);
    p.tag_init_min_sigma_yaw = ours->GetDouble("tag_init_min_sigma_yaw", p.tag_init_min_sigma_yaw);
    p.gate_hit_distance = ours->GetDouble("gate_hit_distance", p.gate_hit_distance);
    p.gate_min_fit = ours->GetDouble("gate_min_fit", p.gate_min_fit);
    p.tag_conflict_distance = ours->GetDouble("tag_conflict_distance", p.tag_conflict_distance);
    p.tag_conflict_yaw = ours->GetDouble("tag_conflict_yaw", p.tag_conflict_yaw);
    p.gate_fit_margin = ours->GetDouble("gate_fit_margin", p.gate_fit_margin);
    p.lost_var_xy = ours->GetDouble("lost_var_xy", p.lost_var_xy);
    p.lost_var_yaw = ours->GetDouble("lost_var_yaw", p.lost_var_yaw);
    p.lost_fit = ours->GetDouble("lost_fit", p.lost_fit);
    p.lost_cluster_weight = ours->GetDouble("lost_cluster_weight", p.lost_cluster_weight);
    p.converged_cluster_weight = ours->GetDouble("converged_cluster_weight", p.converged_cluster_weight);
    p.lost_fit_scans = ours->GetInt("lost_fit_scans", p.lost_fit_scans);
    p.converged_var_xy = ours->GetDouble("converged_var_xy", p.converged_var_xy);
    p.converged_var_yaw = ours->GetDouble("converged_var_yaw", p.converged_var_yaw);
    p.refine_estimate = ours->GetBool("refine_estimate", p.refine_estimate);
    p.refine_sigma = ours->GetDouble("refine_sigma", p.refine_sigma);
    p.refine_max_beams = ours->GetInt("refine_max_beams", p.refine_max_beams);
    p.lidar_relocalization = ours->GetBool("lidar_relocalization", p.lidar_relocalization);
    ours->CheckAllKeysUsed();
  }
  params.CheckAllKeysUsed();
  if (const std::string why = p.Check(); !why.empty()) {
    throw InputError({path, params.line(), ""}, why);
  }
  return p;
}

}  // namespace twintag::localization
