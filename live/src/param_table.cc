#include "twintag/live/param_table.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <type_traits>

#include "param_access.h"

namespace twintag::live {
namespace {

using localization::AmclParams;
using localization::FilterParams;
using localization::LaserModelType;
using localization::MotionModelParams;
using localization::RecoveryParams;
using localization::RefineParams;
using localization::RobotModelType;
using localization::SensorModelParams;
using localization::TagMeasurementModel;
using localization::TagStartParams;
using tagdb::DetectorOptions;

constexpr ParamSection kFilter = ParamSection::kFilter;
constexpr ParamSection kTwintag = ParamSection::kTwintag;
constexpr ParamSection kNode = ParamSection::kNode;
constexpr ParamSection kIgnored = ParamSection::kIgnored;
constexpr const char* kSame = nullptr;

template <auto Group, auto Field>
constexpr ParamAccess Amcl() {
  return FieldAccess<&NodeParams::amcl, Group, Field>();
}

// The keys whose setting says more than the value: a choice of names, a
// flag that the key was given, a unit that differs from the field's.
constexpr ParamAccess LaserModel() {
  return {ParamType::kString,
          [](const NodeParams& p) -> ParamValue {
            return std::string(p.amcl.sensor.laser_model_type == LaserModelType::kBeam ? "beam"
                                                                                       : "likelihood_field");
          },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            const std::string& model = std::get<std::string>(v);
            if (model == "likelihood_field") {
              p->amcl.sensor.laser_model_type = LaserModelType::kLikelihoodField;
            } else if (model == "beam") {
              p->amcl.sensor.laser_model_type = LaserModelType::kBeam;
            } else {
              return "'" + model +
                     "' is not supported (likelihood_field or beam; likelihood_field_prob is not)";
            }
            return "";
          }};
}

constexpr ParamAccess RobotModel() {
  return {ParamType::kString,
          [](const NodeParams& p) -> ParamValue {
            return std::string(p.amcl.motion.robot_model_type == RobotModelType::kOmni
                                   ? "nav2_amcl::OmniMotionModel"
                                   : "nav2_amcl::DifferentialMotionModel");
          },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            const std::string& model = std::get<std::string>(v);
            // nav2's plugin names, twintag's words, ROS 1 amcl's odom_model_type.
            if (model == "nav2_amcl::DifferentialMotionModel" || model == "differential" || model == "diff" ||
                model == "diff-corrected") {
              p->amcl.motion.robot_model_type = RobotModelType::kDifferential;
            } else if (model == "nav2_amcl::OmniMotionModel" || model == "omnidirectional" ||
                       model == "omni" || model == "omni-corrected") {
              p->amcl.motion.robot_model_type = RobotModelType::kOmni;
            } else {
              return "'" + model +
                     "' is not supported (nav2_amcl::DifferentialMotionModel or nav2_amcl::OmniMotionModel; "
                     "ROS 1: diff or omni)";
            }
            p->amcl.motion.robot_model_type_given = true;
            return "";
          }};
}

constexpr ParamAccess OdometryScale() {
  return {ParamType::kDouble, [](const NodeParams& p) -> ParamValue { return p.amcl.motion.odometry_scale; },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            p->amcl.motion.odometry_scale = std::get<double>(v);
            p->amcl.motion.odometry_scale_given = true;
            return "";
          }};
}

// One of the odometry's noise figures: any of them given means the noise is given.
template <double MotionModelParams::*Field>
constexpr ParamAccess OdometryNoise() {
  return {ParamType::kDouble, [](const NodeParams& p) -> ParamValue { return p.amcl.motion.*Field; },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            p->amcl.motion.*Field = std::get<double>(v);
            p->amcl.motion.odometry_noise_given = true;
            return "";
          }};
}

constexpr ParamAccess SelectiveResampling() {
  return {ParamType::kBool,
          [](const NodeParams& p) -> ParamValue { return p.amcl.filter.resample_ess_fraction < 1.0; },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            p->amcl.filter.resample_ess_fraction = std::get<bool>(v) ? 0.5 : 1.0;
            return "";
          }};
}

constexpr ParamAccess SavePoseRate() {
  return {ParamType::kDouble,
          [](const NodeParams& p) -> ParamValue { return 1.0 / p.live.pose_file_period_s; },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            const double rate = std::get<double>(v);
            if (!(rate > 0.0) || !std::isfinite(rate)) return "must be > 0 (Hz)";
            p->live.pose_file_period_s = 1.0 / rate;
            return "";
          }};
}

// One coordinate of the configured initial pose; setting any sets the pose.
template <int kIndex>
constexpr ParamAccess InitialPose() {
  return {ParamType::kDouble,
          [](const NodeParams& p) -> ParamValue {
            const Pose2 pose = p.initial_pose.value_or(Pose2(0.0, 0.0, 0.0));
            return kIndex == 0 ? pose.x : kIndex == 1 ? pose.y : pose.yaw;
          },
          [](const ParamValue& v, NodeParams* p) -> std::string {
            Pose2 pose = p->initial_pose.value_or(Pose2(0.0, 0.0, 0.0));
            const double value = std::get<double>(v);
            if (kIndex == 0) pose = Pose2(value, pose.y, pose.yaw);
            if (kIndex == 1) pose = Pose2(pose.x, value, pose.yaw);
            if (kIndex == 2) pose = Pose2(pose.x, pose.y, NormalizeAngle(value));
            p->initial_pose = pose;
            return "";
          }};
}

constexpr ParamAccess BeamSkip() {
  return {ParamType::kBool, [](const NodeParams&) -> ParamValue { return false; },
          [](const ParamValue& v, NodeParams*) -> std::string {
            return std::get<bool>(v) ? "beam skipping is not supported; set it to false" : "";
          }};
}

// Accepted with any value, for a launch file's sake; no effect.
constexpr ParamAccess Ignored(ParamType type) { return {type, nullptr, nullptr}; }

constexpr unsigned t = kBothFrontends, nav2 = kNav2Style, ros1 = kRos1;
constexpr ParamAccess ig_b = Ignored(ParamType::kBool), ig_d = Ignored(ParamType::kDouble);
constexpr ParamAccess ig_s = Ignored(ParamType::kString);

// name, section, ROS 1 amcl's name, frontends, unit, range, meaning, access[, default note]
constexpr ParamSpec kParams[] = {
    // nav2 amcl's filter keys.
    {"min_particles", kFilter, kSame, t, "", ">= 1", "fewest particles the KLD sampling keeps",
     Amcl<&AmclParams::filter, &FilterParams::min_particles>()},
    {"max_particles", kFilter, kSame, t, "", ">= min_particles", "most particles",
     Amcl<&AmclParams::filter, &FilterParams::max_particles>()},
    {"pf_err", kFilter, "kld_err", t, "", "(0, 1)", "KLD bound on the error of the sampled distribution",
     Amcl<&AmclParams::filter, &FilterParams::pf_err>()},
    {"pf_z", kFilter, "kld_z", t, "", "> 0", "KLD: used as the normal quantile itself, as nav2 does",
     Amcl<&AmclParams::filter, &FilterParams::pf_z>()},
    {"alpha1", kFilter, "odom_alpha1", t, "", ">= 0", "rotation noise from rotation",
     Amcl<&AmclParams::motion, &MotionModelParams::alpha1>()},
    {"alpha2", kFilter, "odom_alpha2", t, "", ">= 0", "rotation noise from translation",
     Amcl<&AmclParams::motion, &MotionModelParams::alpha2>()},
    {"alpha3", kFilter, "odom_alpha3", t, "", ">= 0", "translation noise from translation",
     Amcl<&AmclParams::motion, &MotionModelParams::alpha3>()},
    {"alpha4", kFilter, "odom_alpha4", t, "", ">= 0", "translation noise from rotation",
     Amcl<&AmclParams::motion, &MotionModelParams::alpha4>()},
    {"alpha5", kFilter, "odom_alpha5", t, "", ">= 0", "strafe noise (omnidirectional only)",
     Amcl<&AmclParams::motion, &MotionModelParams::alpha5>()},
    {"laser_model_type", kFilter, kSame, t, "", "likelihood_field | beam", "the laser's sensor model",
     LaserModel()},
    {"z_hit", kFilter, "laser_z_hit", t, "", ">= 0", "weight of the hit component",
     Amcl<&AmclParams::sensor, &SensorModelParams::z_hit>()},
    {"z_short", kFilter, "laser_z_short", t, "", ">= 0", "weight of the short component (beam model)",
     Amcl<&AmclParams::sensor, &SensorModelParams::z_short>()},
    {"z_max", kFilter, "laser_z_max", t, "", ">= 0", "weight of the max-range component (beam model)",
     Amcl<&AmclParams::sensor, &SensorModelParams::z_max>()},
    {"z_rand", kFilter, "laser_z_rand", t, "", ">= 0", "weight of the random component",
     Amcl<&AmclParams::sensor, &SensorModelParams::z_rand>()},
    {"sigma_hit", kFilter, "laser_sigma_hit", t, "m", "> 0", "standard deviation of a hit",
     Amcl<&AmclParams::sensor, &SensorModelParams::sigma_hit>()},
    {"lambda_short", kFilter, "laser_lambda_short", t, "1/m", "> 0", "decay of the short component",
     Amcl<&AmclParams::sensor, &SensorModelParams::lambda_short>()},
    {"laser_likelihood_max_dist", kFilter, kSame, t, "m", "> 0", "the distance field's clamp",
     Amcl<&AmclParams::sensor, &SensorModelParams::laser_likelihood_max_dist>()},
    {"laser_max_range", kFilter, kSame, t, "m", "finite", "-1: the sensor's range_max",
     Amcl<&AmclParams::sensor, &SensorModelParams::laser_max_range>()},
    {"laser_min_range", kFilter, kSame, t, "m", "finite", "-1: the sensor's range_min",
     Amcl<&AmclParams::sensor, &SensorModelParams::laser_min_range>()},
    {"max_beams", kFilter, "laser_max_beams", t, "", ">= 2", "beams the sensor model evaluates per scan",
     Amcl<&AmclParams::sensor, &SensorModelParams::max_beams>()},
    {"update_min_d", kFilter, kSame, t, "m", ">= 0", "travel before a filter update",
     Amcl<&AmclParams::filter, &FilterParams::update_min_d>()},
    {"update_min_a", kFilter, kSame, t, "rad", ">= 0", "turn before a filter update",
     Amcl<&AmclParams::filter, &FilterParams::update_min_a>()},
    {"resample_interval", kFilter, kSame, t, "", ">= 1", "filter updates between resamplings",
     Amcl<&AmclParams::filter, &FilterParams::resample_interval>()},
    {"recovery_alpha_slow", kFilter, kSame, t, "", "[0, 1]",
     "slow average of the weights for random injection (nav2: 0, no recovery)",
     Amcl<&AmclParams::recovery, &RecoveryParams::recovery_alpha_slow>()},
    {"recovery_alpha_fast", kFilter, kSame, t, "", "[0, 1]",
     "fast average of the weights for random injection (nav2: 0)",
     Amcl<&AmclParams::recovery, &RecoveryParams::recovery_alpha_fast>()},
    {"robot_model_type", kFilter, "odom_model_type", t, "",
     "nav2_amcl::DifferentialMotionModel | nav2_amcl::OmniMotionModel (ROS 1: diff, omni, -corrected)",
     "the drive's motion model", RobotModel(), "the dataset's drive"},
    {"initial_cov_xx", kFilter, kSame, t, "m^2", ">= 0", "initial cloud's x variance (a given pose)",
     Amcl<&AmclParams::filter, &FilterParams::initial_cov_xx>()},
    {"initial_cov_yy", kFilter, kSame, t, "m^2", ">= 0", "initial cloud's y variance",
     Amcl<&AmclParams::filter, &FilterParams::initial_cov_yy>()},
    {"initial_cov_aa", kFilter, kSame, t, "rad^2", ">= 0", "initial cloud's yaw variance",
     Amcl<&AmclParams::filter, &FilterParams::initial_cov_aa>()},
    {"selective_resampling", kFilter, kSame, ros1, "", "bool",
     "ROS 1 amcl's: true sets resample_ess_fraction 0.5, false 1.0", SelectiveResampling()},
    // twintag's filter keys.
    {"resample_ess_fraction", kTwintag, kSame, t, "", "[0, 1]",
     "resample only when the effective sample size falls below this share (1: always)",
     Amcl<&AmclParams::filter, &FilterParams::resample_ess_fraction>()},
    {"tag_init_particles", kTwintag, kSame, t, "", ">= 1", "particles drawn around a tag fix",
     Amcl<&AmclParams::tags, &TagStartParams::tag_init_particles>()},
    {"tag_init_min_sigma_xy", kTwintag, kSame, t, "m", ">= 0", "floor added to a fix's position sigma",
     Amcl<&AmclParams::tags, &TagStartParams::tag_init_min_sigma_xy>()},
    {"tag_init_min_sigma_yaw", kTwintag, kSame, t, "rad", ">= 0", "floor added to a fix's yaw sigma",
     Amcl<&AmclParams::tags, &TagStartParams::tag_init_min_sigma_yaw>()},
    {"gate_hit_distance", kTwintag, kSame, t, "m", "> 0",
     "a beam end this close to a wall counts as fitting (the LiDAR gate, the score)",
     Amcl<&AmclParams::tags, &TagStartParams::gate_hit_distance>()},
    {"gate_min_fit", kTwintag, kSame, t, "", "[0, 1]", "share of beams a tag fix must fit to be taken",
     Amcl<&AmclParams::tags, &TagStartParams::gate_min_fit>()},
    {"tag_conflict_distance", kTwintag, kSame, t, "m", "> 0",
     "a fix this far from the tracked estimate is a conflict",
     Amcl<&AmclParams::tags, &TagStartParams::tag_conflict_distance>()},
    {"tag_conflict_yaw", kTwintag, kSame, t, "rad", "> 0", "a fix this far off in yaw is a conflict",
     Amcl<&AmclParams::tags, &TagStartParams::tag_conflict_yaw>()},
    {"gate_fit_margin", kTwintag, kSame, t, "", "[0, 1]",
     "a conflicting fix wins if the scan fits it at least as well, minus this",
     Amcl<&AmclParams::tags, &TagStartParams::gate_fit_margin>()},
    {"lost_var_xy", kTwintag, kSame, t, "m^2", "> 0", "lost when var_x + var_y exceeds this",
     Amcl<&AmclParams::recovery, &RecoveryParams::lost_var_xy>()},
    {"lost_var_yaw", kTwintag, kSame, t, "rad^2", "> 0", "lost when the yaw variance exceeds this",
     Amcl<&AmclParams::recovery, &RecoveryParams::lost_var_yaw>()},
    {"lost_cluster_weight", kTwintag, kSame, t, "", "[0, 1]",
     "lost when the best cluster's share of the weight falls below this",
     Amcl<&AmclParams::recovery, &RecoveryParams::lost_cluster_weight>()},
    {"lost_fit", kTwintag, kSame, t, "", "[0, 1]", "a scan fitting the estimate worse than this is doubtful",
     Amcl<&AmclParams::recovery, &RecoveryParams::lost_fit>()},
    {"lost_fit_scans", kTwintag, kSame, t, "", ">= 1", "lost after this many such scans in a row",
     Amcl<&AmclParams::recovery, &RecoveryParams::lost_fit_scans>()},
    {"doubtful_sigma", kTwintag, kSame, t, "m", ">= 0",
     "doubtful while the position sigma (major axis) exceeds this; 0: never",
     Amcl<&AmclParams::recovery, &RecoveryParams::doubtful_sigma>()},
    {"converged_var_xy", kTwintag, kSame, t, "m^2", "> 0",
     "a global start tracks once var_x + var_y is below",
     Amcl<&AmclParams::recovery, &RecoveryParams::converged_var_xy>()},
    {"converged_var_yaw", kTwintag, kSame, t, "rad^2", "> 0", "... and the yaw variance below this",
     Amcl<&AmclParams::recovery, &RecoveryParams::converged_var_yaw>()},
    {"converged_cluster_weight", kTwintag, kSame, t, "", "[0, 1]",
     "... and the best cluster holds this share",
     Amcl<&AmclParams::recovery, &RecoveryParams::converged_cluster_weight>()},
    {"refine_estimate", kTwintag, kSame, t, "", "bool", "refine the estimate against the map on every scan",
     Amcl<&AmclParams::refine, &RefineParams::refine_estimate>()},
    {"refine_sigma", kTwintag, kSame, t, "m", "> 0", "the refinement's prior around the filter's estimate",
     Amcl<&AmclParams::refine, &RefineParams::refine_sigma>()},
    {"refine_max_beams", kTwintag, kSame, t, "", ">= 3", "beams the refinement uses",
     Amcl<&AmclParams::refine, &RefineParams::refine_max_beams>()},
    {"refine_point_sigma", kTwintag, kSame, t, "m", "> 0", "the refinement's effective per-point noise",
     Amcl<&AmclParams::refine, &RefineParams::refine_point_sigma>()},
    {"refine_constrained_sigma", kTwintag, kSame, t, "m", "> 0",
     "a direction the refinement pins better than this is taken from the scan",
     Amcl<&AmclParams::refine, &RefineParams::refine_constrained_sigma>()},
    {"degraded_sigma", kTwintag, kSame, t, "m", "> 0",
     "degraded while the weakest direction's sigma exceeds this (a corridor)",
     Amcl<&AmclParams::refine, &RefineParams::degraded_sigma>()},
    {"lidar_relocalization", kTwintag, kSame, t, "", "bool", "without a camera: let the LiDAR leave lost",
     Amcl<&AmclParams::recovery, &RecoveryParams::lidar_relocalization>()},
    {"odometry_scale", kTwintag, kSame, t, "", "[0.9, 1.1]", "the odometry's distance scale", OdometryScale(),
     "the map folder's odometry.yaml, else 1"},
    {"learn_odometry_scale", kTwintag, kSame, t, "", "bool", "go on learning the scale from the scans",
     Amcl<&AmclParams::motion, &MotionModelParams::learn_odometry_scale>()},
    {"learn_odometry_noise", kTwintag, kSame, t, "", "bool",
     "learn the odometry's noise on the way when nothing gives it",
     Amcl<&AmclParams::motion, &MotionModelParams::learn_odometry_noise>()},
    {"odometry_scale_prior_m", kTwintag, kSame, t, "m", ">= 0",
     "what odometry_scale is worth, in metres of learnt segments",
     Amcl<&AmclParams::motion, &MotionModelParams::odometry_scale_prior_m>()},
    {"odometry_scale_sigma", kTwintag, kSame, t, "", "(0, 0.5)",
     "the scale's standard deviation before the scans teach it",
     Amcl<&AmclParams::motion, &MotionModelParams::odometry_scale_sigma>()},
    {"odometry_along_sigma", kTwintag, kSame, t, "m/sqrt(m)", "[0, 1)",
     "the odometry's noise along its travel (given: > 0)",
     OdometryNoise<&MotionModelParams::odometry_along_sigma>(), "the map folder's odometry.yaml"},
    {"odometry_lateral_sigma", kTwintag, kSame, t, "m/sqrt(m)", "[0, 1)", "... across its travel",
     OdometryNoise<&MotionModelParams::odometry_lateral_sigma>(), "the map folder's odometry.yaml"},
    {"odometry_yaw_sigma_per_m", kTwintag, kSame, t, "rad/sqrt(m)", "[0, 1)", "... in yaw per metre",
     OdometryNoise<&MotionModelParams::odometry_yaw_sigma_per_m>(), "the map folder's odometry.yaml"},
    {"odometry_yaw_sigma_per_rad", kTwintag, kSame, t, "rad/sqrt(rad)", "[0, 1)", "... in yaw per radian",
     OdometryNoise<&MotionModelParams::odometry_yaw_sigma_per_rad>(), "the map folder's odometry.yaml"},
    // The node's.
    {"global_frame_id", kNode, kSame, t, "", "non-empty", "the map frame",
     FieldAccess<&NodeParams::global_frame_id>()},
    {"odom_frame_id", kNode, kSame, t, "", "non-empty", "the odometry frame",
     FieldAccess<&NodeParams::odom_frame_id>()},
    {"base_frame_id", kNode, kSame, t, "", "non-empty", "the robot's base frame",
     FieldAccess<&NodeParams::base_frame_id>()},
    {"tf_broadcast", kNode, kSame, t, "", "bool", "publish map -> odom",
     FieldAccess<&NodeParams::tf_broadcast>()},
    {"transform_tolerance", kNode, kSame, t, "s", ">= 0", "map -> odom is stamped this far ahead",
     FieldAccess<&NodeParams::transform_tolerance>()},
    {"use_map_topic", kNode, kSame, t, "", "bool", "take the map from the map topic, not map_yaml",
     FieldAccess<&NodeParams::use_map_topic>()},
    {"first_map_only", kNode, kSame, t, "", "bool", "keep the first map received",
     FieldAccess<&NodeParams::first_map_only>()},
    {"map_yaml", kNode, kSame, t, "", "path", "the map to load and serve (map_server's map.yaml)",
     FieldAccess<&NodeParams::map_yaml>()},
    {"tag_db", kNode, kSame, t, "", "path", "the tag database; empty: LiDAR only",
     FieldAccess<&NodeParams::tag_db>()},
    {"image_transport", kNode, kSame, t, "", "raw | compressed", "how images arrive",
     FieldAccess<&NodeParams::image_transport>()},
    {"params_file", kNode, kSame, ros1, "", "path", "a nav2 amcl.yaml read before the ~ parameters",
     FieldAccess<&NodeParams::params_file>()},
    {"pose_file", kNode, kSame, t, "", "path", "where the last pose is kept across restarts; empty: not kept",
     FieldAccess<&NodeParams::live, &LiveOptions::pose_file>()},
    {"save_pose_rate", kNode, kSame, t, "Hz", "> 0", "the pose file is rewritten at most this often",
     SavePoseRate()},
    {"pose_file_min_fit", kNode, kSame, t, "", "<= 1",
     "the first scan must fit the saved pose this well (< 0: gate_min_fit)",
     FieldAccess<&NodeParams::live, &LiveOptions::pose_file_min_fit>()},
    {"global_tag_max_age", kNode, kSame, t, "s", ">= 0",
     "global localization starts at once from a tag pair this recent",
     FieldAccess<&NodeParams::live, &LiveOptions::global_tag_max_age_s>()},
    {"global_tag_wait", kNode, kSame, t, "s", ">= 0",
     "... else waits this long for one before a uniform cloud",
     FieldAccess<&NodeParams::live, &LiveOptions::global_tag_wait_s>()},
    {"initial_pose_x", kNode, kSame, t, "m", "", "start here (any of the three given)", InitialPose<0>(),
     "unset: the tags or the pose file"},
    {"initial_pose_y", kNode, kSame, t, "m", "", "", InitialPose<1>(), "unset"},
    {"initial_pose_a", kNode, kSame, t, "rad", "", "", InitialPose<2>(), "unset"},
    {"seed", kNode, kSame, t, "", ">= 0", "the filter's random seed", FieldAccess<&NodeParams::seed>()},
    {"tag_decimate", kNode, kSame, t, "", ">= 1", "the tag detector's quad_decimate",
     FieldAccess<&NodeParams::detector, &DetectorOptions::decimate>()},
    {"tag_upsample", kNode, kSame, t, "", "1 | 2", "2: search a 2x enlarged image too (small tags)",
     FieldAccess<&NodeParams::detector, &DetectorOptions::upsample>()},
    {"tag_noise_scale", kNode, kSame, t, "", "> 0", "the tag measurement model's pixel noise times this",
     FieldAccess<&NodeParams::measurement, &TagMeasurementModel::noise_scale>()},
    {"tag_min_position_sigma", kNode, kSame, t, "m", "> 0", "floor of a tag position's sigma",
     FieldAccess<&NodeParams::measurement, &TagMeasurementModel::min_position_sigma_m>()},
    // Accepted and ignored.
    {"do_beamskip", kIgnored, kSame, t, "", "false", "beam skipping is not supported: true is refused",
     BeamSkip()},
    {"beam_skip_distance", kIgnored, kSame, t, "m", "", "", ig_d},
    {"beam_skip_threshold", kIgnored, kSame, t, "", "", "", ig_d},
    {"beam_skip_error_threshold", kIgnored, kSame, t, "", "", "", ig_d},
    {"scan_topic", kIgnored, kSame, nav2, "", "", "remap scan instead", ig_s},
    {"map_topic", kIgnored, kSame, nav2, "", "", "remap map instead", ig_s},
    {"set_initial_pose", kIgnored, kSame, nav2, "", "", "", ig_b},
    {"initial_pose", kIgnored, kSame, nav2, "", "", "nav2's {x, y, z, yaw}", ig_d},
    {"always_reset_initial_pose", kIgnored, kSame, nav2, "", "", "", ig_b},
    {"use_sim_time", kIgnored, kSame, nav2, "", "", "", ig_b},
    {"bond_disable_heartbeat_timeout", kIgnored, kSame, nav2, "", "", "", ig_b},
    {"introspection_mode", kIgnored, kSame, nav2, "", "", "", ig_s},
    {"gui_publish_rate", kIgnored, kSame, ros1, "", "", "", ig_d},
    {"laser_model_type_beam_skip", kIgnored, kSame, ros1, "", "", "", ig_s},
    {"restore_defaults", kIgnored, kSame, ros1, "", "", "", ig_b},
    {"force_update_after_initialpose", kIgnored, kSame, ros1, "", "", "", ig_b},
    {"force_update_after_set_map", kIgnored, kSame, ros1, "", "", "", ig_b},
    {"receive_map_topic", kIgnored, kSame, ros1, "", "", "", ig_b},
};

}  // namespace

const ParamTable& NodeParamTable() {
  static const ParamTable table(std::begin(kParams), std::end(kParams));
  return table;
}

}  // namespace twintag::live
