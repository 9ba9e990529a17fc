#include "node_params.h"

#include <XmlRpcValue.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "twintag/common/errors.h"

namespace twintag::ros_node {
namespace {

using localization::AmclParams;
using localization::FilterParams;
using localization::MotionModelParams;
using localization::RecoveryParams;
using localization::RefineParams;
using localization::SensorModelParams;
using localization::TagStartParams;

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  bool Has(const std::string& name) const { return nh_.hasParam(name); }

  double Double(const std::string& name, double fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return fallback;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    throw std::runtime_error(Name(name) + ": expected a number");
  }
  int Int(const std::string& name, int fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return fallback;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      const double d = static_cast<double>(v);
      if (d == std::floor(d) && std::abs(d) < 1e9) return static_cast<int>(d);
    }
    throw std::runtime_error(Name(name) + ": expected an integer");
  }
  bool Bool(const std::string& name, bool fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return fallback;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return static_cast<bool>(v);
    throw std::runtime_error(Name(name) + ": expected true or false");
  }
  std::string String(const std::string& name, const std::string& fallback) const {
    XmlRpc::XmlRpcValue v;
    if (!nh_.getParam(name, v)) return fallback;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return static_cast<std::string>(v);
    throw std::runtime_error(Name(name) + ": expected a string");
  }
  std::string Name(const std::string& name) const { return nh_.resolveName(name); }

 private:
  const ros::NodeHandle& nh_;
};

// ROS 1 amcl's names for the filter's keys (nav2 renamed a few).
const std::map<std::string, std::function<void(const ParamReader&, const std::string&, AmclParams*)>>&
AmclKeys() {
  using Setter = std::function<void(const ParamReader&, const std::string&, AmclParams*)>;
  static const auto* keys = [] {
    auto* m = new std::map<std::string, Setter>;
    // A key sets one field of one model's parameters: (group, field).
    const auto d = [m](const std::string& name, auto group, auto field) {
      (*m)[name] = [group, field](const ParamReader& r, const std::string& n, AmclParams* p) {
        (p->*group).*field = r.Double(n, (p->*group).*field);
      };
    };
    const auto i = [m](const std::string& name, auto group, auto field) {
      (*m)[name] = [group, field](const ParamReader& r, const std::string& n, AmclParams* p) {
        (p->*group).*field = r.Int(n, (p->*group).*field);
      };
    };
    const auto b = [m](const std::string& name, auto group, auto field) {
      (*m)[name] = [group, field](const ParamReader& r, const std::string& n, AmclParams* p) {
        (p->*group).*field = r.Bool(n, (p->*group).*field);
      };
    };
    i("min_particles", &AmclParams::filter, &FilterParams::min_particles);
    i("max_particles", &AmclParams::filter, &FilterParams::max_particles);
    d("kld_err", &AmclParams::filter, &FilterParams::pf_err);
    d("kld_z", &AmclParams::filter, &FilterParams::pf_z);
    d("odom_alpha1", &AmclParams::motion, &MotionModelParams::alpha1);
    d("odom_alpha2", &AmclParams::motion, &MotionModelParams::alpha2);
    d("odom_alpha3", &AmclParams::motion, &MotionModelParams::alpha3);
    d("odom_alpha4", &AmclParams::motion, &MotionModelParams::alpha4);
    d("odom_alpha5", &AmclParams::motion, &MotionModelParams::alpha5);
    d("laser_z_hit", &AmclParams::sensor, &SensorModelParams::z_hit);
    d("laser_z_short", &AmclParams::sensor, &SensorModelParams::z_short);
    d("laser_z_max", &AmclParams::sensor, &SensorModelParams::z_max);
    d("laser_z_rand", &AmclParams::sensor, &SensorModelParams::z_rand);
    d("laser_sigma_hit", &AmclParams::sensor, &SensorModelParams::sigma_hit);
    d("laser_lambda_short", &AmclParams::sensor, &SensorModelParams::lambda_short);
    d("laser_likelihood_max_dist", &AmclParams::sensor, &SensorModelParams::laser_likelihood_max_dist);
    d("laser_max_range", &AmclParams::sensor, &SensorModelParams::laser_max_range);
    d("laser_min_range", &AmclParams::sensor, &SensorModelParams::laser_min_range);
    i("laser_max_beams", &AmclParams::sensor, &SensorModelParams::max_beams);
    d("update_min_d", &AmclParams::filter, &FilterParams::update_min_d);
    d("update_min_a", &AmclParams::filter, &FilterParams::update_min_a);
    i("resample_interval", &AmclParams::filter, &FilterParams::resample_interval);
    d("recovery_alpha_slow", &AmclParams::recovery, &RecoveryParams::recovery_alpha_slow);
    d("recovery_alpha_fast", &AmclParams::recovery, &RecoveryParams::recovery_alpha_fast);
    d("initial_cov_xx", &AmclParams::filter, &FilterParams::initial_cov_xx);
    d("initial_cov_yy", &AmclParams::filter, &FilterParams::initial_cov_yy);
    d("initial_cov_aa", &AmclParams::filter, &FilterParams::initial_cov_aa);
    // twintag's keys, as in its nav2-style file (docs/localization.md).
    d("resample_ess_fraction", &AmclParams::filter, &FilterParams::resample_ess_fraction);
    i("tag_init_particles", &AmclParams::tags, &TagStartParams::tag_init_particles);
    d("tag_init_min_sigma_xy", &AmclParams::tags, &TagStartParams::tag_init_min_sigma_xy);
    d("tag_init_min_sigma_yaw", &AmclParams::tags, &TagStartParams::tag_init_min_sigma_yaw);
    d("gate_hit_distance", &AmclParams::tags, &TagStartParams::gate_hit_distance);
    d("gate_min_fit", &AmclParams::tags, &TagStartParams::gate_min_fit);
    d("tag_conflict_distance", &AmclParams::tags, &TagStartParams::tag_conflict_distance);
    d("tag_conflict_yaw", &AmclParams::tags, &TagStartParams::tag_conflict_yaw);
    d("gate_fit_margin", &AmclParams::tags, &TagStartParams::gate_fit_margin);
    d("lost_var_xy", &AmclParams::recovery, &RecoveryParams::lost_var_xy);
    d("lost_var_yaw", &AmclParams::recovery, &RecoveryParams::lost_var_yaw);
    d("lost_cluster_weight", &AmclParams::recovery, &RecoveryParams::lost_cluster_weight);
    d("lost_fit", &AmclParams::recovery, &RecoveryParams::lost_fit);
    i("lost_fit_scans", &AmclParams::recovery, &RecoveryParams::lost_fit_scans);
    d("doubtful_sigma", &AmclParams::recovery, &RecoveryParams::doubtful_sigma);
    d("converged_var_xy", &AmclParams::recovery, &RecoveryParams::converged_var_xy);
    d("converged_var_yaw", &AmclParams::recovery, &RecoveryParams::converged_var_yaw);
    d("converged_cluster_weight", &AmclParams::recovery, &RecoveryParams::converged_cluster_weight);
    b("refine_estimate", &AmclParams::refine, &RefineParams::refine_estimate);
    d("refine_sigma", &AmclParams::refine, &RefineParams::refine_sigma);
    i("refine_max_beams", &AmclParams::refine, &RefineParams::refine_max_beams);
    d("refine_point_sigma", &AmclParams::refine, &RefineParams::refine_point_sigma);
    d("refine_constrained_sigma", &AmclParams::refine, &RefineParams::refine_constrained_sigma);
    d("degraded_sigma", &AmclParams::refine, &RefineParams::degraded_sigma);
    b("lidar_relocalization", &AmclParams::recovery, &RecoveryParams::lidar_relocalization);
    d("odometry_scale", &AmclParams::motion, &MotionModelParams::odometry_scale);
    b("learn_odometry_scale", &AmclParams::motion, &MotionModelParams::learn_odometry_scale);
    b("learn_odometry_noise", &AmclParams::motion, &MotionModelParams::learn_odometry_noise);
    d("odometry_scale_prior_m", &AmclParams::motion, &MotionModelParams::odometry_scale_prior_m);
    d("odometry_scale_sigma", &AmclParams::motion, &MotionModelParams::odometry_scale_sigma);
    d("odometry_along_sigma", &AmclParams::motion, &MotionModelParams::odometry_along_sigma);
    d("odometry_lateral_sigma", &AmclParams::motion, &MotionModelParams::odometry_lateral_sigma);
    d("odometry_yaw_sigma_per_m", &AmclParams::motion, &MotionModelParams::odometry_yaw_sigma_per_m);
    d("odometry_yaw_sigma_per_rad", &AmclParams::motion, &MotionModelParams::odometry_yaw_sigma_per_rad);
    return m;
  }();
  return *keys;
}

// amcl's parameters with no meaning here: accepted so a launch file keeps
// working, reported once at start-up.
const std::set<std::string>& IgnoredAmclKeys() {
  static const std::set<std::string> keys = {"gui_publish_rate",
                                             "laser_model_type_beam_skip",
                                             "do_beamskip",
                                             "beam_skip_distance",
                                             "beam_skip_threshold",
                                             "beam_skip_error_threshold",
                                             "restore_defaults",
                                             "force_update_after_initialpose",
                                             "force_update_after_set_map",
                                             "receive_map_topic"};
  return keys;
}

// The node's own (non-filter) keys.
const std::set<std::string>& NodeKeys() {
  static const std::set<std::string> keys = {"params_file",
                                             "global_frame_id",
                                             "odom_frame_id",
                                             "base_frame_id",
                                             "tf_broadcast",
                                             "transform_tolerance",
                                             "use_map_topic",
                                             "first_map_only",
                                             "map_yaml",
                                             "tag_db",
                                             "image_transport",
                                             "pose_file",
                                             "save_pose_rate",
                                             "pose_file_min_fit",
                                             "global_tag_max_age",
                                             "global_tag_wait",
                                             "initial_pose_x",
                                             "initial_pose_y",
                                             "initial_pose_a",
                                             "seed",
                                             "tag_decimate",
                                             "tag_upsample",
                                             "tag_noise_scale",
                                             "tag_min_position_sigma",
                                             "laser_model_type",
                                             "odom_model_type",
                                             "selective_resampling"};
  return keys;
}

}  // namespace

std::string NodeConfig::Check() const {
  if (const std::string why = amcl.Check(); !why.empty()) return why;
  if (const std::string why = live.Check(); !why.empty()) return why;
  if (const std::string why = detector.Check(); !why.empty()) return "tag detector: " + why;
  if (const std::string why = fix.Check(); !why.empty()) return "tag fix: " + why;
  if (const std::string why = measurement.Check(); !why.empty()) return "tag measurement: " + why;
  if (!use_map_topic && map_yaml.empty()) return "~map_yaml is required unless ~use_map_topic is true";
  if (image_transport != "raw" && image_transport != "compressed")
    return "~image_transport must be raw or compressed, not " + image_transport;
  if (!(transform_tolerance >= 0.0)) return "~transform_tolerance must be >= 0";
  if (global_frame_id.empty() || odom_frame_id.empty() || base_frame_id.empty())
    return "frame ids must not be empty";
  return "";
}

NodeConfig ReadNodeConfig(const ros::NodeHandle& private_nh) {
  const ParamReader r(private_nh);
  NodeConfig c;
  // Unknown keys first: a typo must not silently leave a default.
  std::vector<std::string> names;
  ros::NodeHandle(private_nh).getParamNames(names);
  const std::string prefix = private_nh.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    std::string key = full.substr(prefix.size());
    key = key.substr(0, key.find('/'));  // A struct's members belong to it.
    if (AmclKeys().count(key) || NodeKeys().count(key)) continue;
    if (IgnoredAmclKeys().count(key)) {
      if (std::find(c.ignored.begin(), c.ignored.end(), key) == c.ignored.end()) c.ignored.push_back(key);
      continue;
    }
    throw std::runtime_error(full + ": unknown parameter (docs/ros_node.md lists every one)");
  }
  const std::string params_file = r.String("params_file", "");
  if (!params_file.empty())
    c.amcl = localization::ReadAmclParams(params_file);  // InputError names file:line.
  for (const auto& [name, set] : AmclKeys()) {
    if (r.Has(name)) set(r, name, &c.amcl);
  }
  if (r.Has("odometry_scale")) c.amcl.motion.odometry_scale_given = true;
  for (const char* key : localization::kOdometryNoiseKeys) {
    if (r.Has(key)) c.amcl.motion.odometry_noise_given = true;
  }
  if (r.Has("laser_model_type")) {
    const std::string model = r.String("laser_model_type", "");
    if (model == "likelihood_field") {
      c.amcl.sensor.laser_model_type = localization::LaserModelType::kLikelihoodField;
    } else if (model == "beam") {
      c.amcl.sensor.laser_model_type = localization::LaserModelType::kBeam;
    } else {
      throw std::runtime_error(r.Name("laser_model_type") + ": '" + model +
                               "' is not supported (likelihood_field or beam; likelihood_field_prob is not)");
    }
  }
  if (r.Has("odom_model_type")) {
    const std::string model = r.String("odom_model_type", "");
    if (model == "diff" || model == "diff-corrected") {
      c.amcl.motion.robot_model_type = localization::RobotModelType::kDifferential;
    } else if (model == "omni" || model == "omni-corrected") {
      c.amcl.motion.robot_model_type = localization::RobotModelType::kOmni;
    } else {
      throw std::runtime_error(r.Name("odom_model_type") + ": '" + model + "' is not diff or omni");
    }
    c.amcl.motion.robot_model_type_given = true;
  }
  if (r.Has("selective_resampling")) {
    c.amcl.filter.resample_ess_fraction = r.Bool("selective_resampling", true) ? 0.5 : 1.0;
  }
  c.global_frame_id = r.String("global_frame_id", c.global_frame_id);
  c.odom_frame_id = r.String("odom_frame_id", c.odom_frame_id);
  c.base_frame_id = r.String("base_frame_id", c.base_frame_id);
  c.tf_broadcast = r.Bool("tf_broadcast", c.tf_broadcast);
  c.transform_tolerance = r.Double("transform_tolerance", c.transform_tolerance);
  c.use_map_topic = r.Bool("use_map_topic", c.use_map_topic);
  c.first_map_only = r.Bool("first_map_only", c.first_map_only);
  c.map_yaml = r.String("map_yaml", c.map_yaml);
  c.tag_db = r.String("tag_db", c.tag_db);
  c.image_transport = r.String("image_transport", c.image_transport);
  c.live.pose_file = r.String("pose_file", c.live.pose_file);
  const double save_rate = r.Double("save_pose_rate", 1.0 / c.live.pose_file_period_s);
  if (!(save_rate > 0.0)) throw std::runtime_error(r.Name("save_pose_rate") + ": must be > 0 (Hz)");
  c.live.pose_file_period_s = 1.0 / save_rate;
  c.live.pose_file_min_fit = r.Double("pose_file_min_fit", c.live.pose_file_min_fit);
  c.live.global_tag_max_age_s = r.Double("global_tag_max_age", c.live.global_tag_max_age_s);
  c.live.global_tag_wait_s = r.Double("global_tag_wait", c.live.global_tag_wait_s);
  if (r.Has("initial_pose_x") || r.Has("initial_pose_y") || r.Has("initial_pose_a")) {
    c.initial_pose = Pose2(r.Double("initial_pose_x", 0.0), r.Double("initial_pose_y", 0.0),
                           NormalizeAngle(r.Double("initial_pose_a", 0.0)));
  }
  c.seed = static_cast<uint64_t>(r.Int("seed", 1));
  c.detector.decimate = r.Double("tag_decimate", c.detector.decimate);
  c.detector.upsample = r.Int("tag_upsample", c.detector.upsample);
  c.measurement.noise_scale = r.Double("tag_noise_scale", c.measurement.noise_scale);
  c.measurement.min_position_sigma_m = r.Double("tag_min_position_sigma", c.measurement.min_position_sigma_m);
  if (const std::string why = c.Check(); !why.empty()) throw std::runtime_error(prefix + ": " + why);
  return c;
}

}  // namespace twintag::ros_node
