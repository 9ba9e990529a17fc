#pragma once
// AMCL parameters under nav2's names, so a nav2 amcl.yaml can be brought as it
// is, plus twintag's own keys (tag start-up, lost detection, the LiDAR gate).
// The one table of their names, defaults and meanings, and its readers, are
// live/param_table.h; docs/parameters.md lists every key.

#include <string>

namespace twintag::localization {

struct MotionNoise;
struct LikelihoodFieldParams;
struct BeamModelParams;

enum class LaserModelType { kLikelihoodField, kBeam };
enum class RobotModelType { kDifferential, kOmni };

// Each model's parameters, under nav2's names; AmclParams assembles them
// from one nav2 amcl.yaml.

struct MotionModelParams {
  double alpha1 = 0.2;  // Rotation noise from rotation.
  double alpha2 = 0.2;  // Rotation noise from translation.
  double alpha3 = 0.2;  // Translation noise from translation.
  double alpha4 = 0.2;  // Translation noise from rotation.
  double alpha5 = 0.2;  // Strafe noise (omni only).
  RobotModelType robot_model_type = RobotModelType::kDifferential;
  bool robot_model_type_given = false;  // Else the dataset's drive decides.
  // twintag's: the odometry's distance scale (e.g. the one `twintag map`
  // learnt on the commissioning drive), and whether to go on learning it from
  // the scans that fix the robot's motion (mapping::OdometryScale): in a
  // corridor the estimate is carried by the odometry, as far off as its scale.
  double odometry_scale = 1.0;
  bool odometry_scale_given = false;  // Else the map folder's odometry.yaml, if any.
  bool learn_odometry_scale = true;
  // What odometry_scale is worth against the segments learnt (metres of them).
  double odometry_scale_prior_m = 20.0;
  // The scale's own standard deviation before the scans teach it: a tyre's
  // wear when nothing calibrated it; the commissioning drive's sets it from
  // its noise and travel.
  double odometry_scale_sigma = 0.01;
  // The odometry's noise once scaled (mapping::OdometryNoise: standard
  // deviations over 1 m driven or 1 rad turned), what the estimate carried
  // where the scans do not fix it grows by, with the scale's error. From the
  // parameters or the map folder's odometry.yaml; unknown (along 0): nav2's
  // alphas, far wider than most wheels drift.
  double odometry_along_sigma = 0.0;
  double odometry_lateral_sigma = 0.0;
  double odometry_yaw_sigma_per_m = 0.0;
  double odometry_yaw_sigma_per_rad = 0.0;
  bool odometry_noise_given = false;  // Else the map folder's, if it has one: any of the four given.
  bool odometry_noise_known() const { return odometry_along_sigma > 0.0; }
  // Unknown from both (another tool's map): learnt from the same segments as
  // the scale, once mapping::OdometryScale::kMinNoiseSegments are in; the
  // alphas until then.
  bool learn_odometry_noise = true;

  MotionNoise Noise() const;
  std::string Check() const;
};

struct SensorModelParams {
  LaserModelType laser_model_type = LaserModelType::kLikelihoodField;
  double z_hit = 0.5;
  double z_short = 0.05;
  double z_max = 0.05;
  double z_rand = 0.5;
  double sigma_hit = 0.2;
  double lambda_short = 0.1;
  double laser_likelihood_max_dist = 2.0;
  double laser_max_range = -1.0;  // -1: the sensor's range_max.
  double laser_min_range = -1.0;  // -1: the sensor's range_min.
  int max_beams = 60;

  LikelihoodFieldParams LikelihoodField() const;
  BeamModelParams Beam() const;
  std::string Check() const;
};

struct FilterParams {
  int min_particles = 500;
  int max_particles = 2000;
  double pf_err = 0.05;  // KLD bound on the error.
  double pf_z = 0.99;    // Used as the normal quantile itself, as nav2 does.
  double update_min_d = 0.25;
  double update_min_a = 0.2;
  int resample_interval = 1;
  // twintag: selective resampling, only when the effective sample size falls
  // below this fraction of the particle count (1.0 = always, like nav2).
  double resample_ess_fraction = 0.5;
  // Initial cloud for --init pose (nav2 initial_cov_xx / yy / aa).
  double initial_cov_xx = 0.25;
  double initial_cov_yy = 0.25;
  double initial_cov_aa = 0.0685;

  std::string Check() const;
};

// Recovery and lost detection.
struct RecoveryParams {
  // twintag default 0.001 / 0.1 (nav2: 0 / 0, no recovery): injection is what
  // lets the spread grow after a kidnap, which the lost detector watches.
  double recovery_alpha_slow = 0.001;
  double recovery_alpha_fast = 0.1;
  // Lost (the paper's Fig. 2c): the particle spread, or the scan fit at the
  // estimate staying low for lost_fit_scans scans in a row.
  double lost_var_xy = 0.25;         // m^2, var_x + var_y.
  double lost_var_yaw = 0.25;        // rad^2.
  double lost_cluster_weight = 0.5;  // Best cluster's share of the weight.
  double lost_fit = 0.5;
  int lost_fit_scans = 5;
  // Doubtful (still followed, not trusted): from the first scan whose fit is
  // below lost_fit, or while the estimate's position sigma along its major
  // axis exceeds doubtful_sigma (m; 0: never on the sigma). 0.1 m: twice it
  // is the 0.2 m a navigation stack's tolerance usually allows.
  double doubtful_sigma = 0.1;
  // Global start: tracking once the spread falls below these.
  double converged_var_xy = 0.1;
  double converged_var_yaw = 0.05;
  double converged_cluster_weight = 0.8;
  // Without a camera there are no tags to wait for: let LiDAR leave `lost`.
  bool lidar_relocalization = false;

  std::string Check() const;
};

// Tag start-up and the LiDAR agreement gate.
struct TagStartParams {
  // Particles drawn from the tag pose covariance, with floors.
  int tag_init_particles = 300;
  double tag_init_min_sigma_xy = 0.03;
  double tag_init_min_sigma_yaw = 0.01;
  // Share of valid beams whose end point lies within gate_hit_distance of an
  // occupied cell at the candidate pose.
  double gate_hit_distance = 0.15;
  double gate_min_fit = 0.6;
  // A tag fix differing from a tracked estimate by more than this is a
  // conflict: it wins (re-localization) only if the scan fits it at least as
  // well, minus gate_fit_margin.
  double tag_conflict_distance = 0.5;
  double tag_conflict_yaw = 0.35;
  double gate_fit_margin = 0.05;

  std::string Check() const;
};

// Sub-cell refinement of the estimate on every scan (scan_refiner.h).
struct RefineParams {
  bool refine_estimate = true;
  double refine_sigma = 0.05;
  int refine_max_beams = 180;
  // The refinement's effective per-point noise (ScanRefinerOptions::point_sigma_m).
  double refine_point_sigma = 0.012;
  // A direction the refinement pins to better than this (m; rad at 1 m) is
  // taken from the scan; the others are carried by the odometry.
  double refine_constrained_sigma = 0.012;
  // The estimate is degraded while its position is less certain than this
  // (standard deviation along its weakest direction, m): the scan stopped
  // constraining a direction (a corridor) and the odometry carries it. Twice
  // it is the 5 cm a navigation stack's tracking tolerance asks of a pose
  // that is not flagged (95% with an honest covariance).
  double degraded_sigma = 0.025;

  std::string Check() const;
};

struct AmclParams {
  MotionModelParams motion;
  SensorModelParams sensor;
  FilterParams filter;
  RecoveryParams recovery;
  TagStartParams tags;
  RefineParams refine;

  std::string Check() const;  // Empty if valid, else the first bad key.
};

// Unless the parameters give odometry_scale: the scale of the map folder's
// odometry.yaml beside `map_yaml` (the commissioning drive's), worth the
// travel it was learnt over. Returns a line for the user saying what was
// used, empty when there is no such file; a file that does not read is
// reported in the line and left out (the run goes on at the default scale).
std::string ApplyMapOdometryCalibration(const std::string& map_yaml, AmclParams* params);

}  // namespace twintag::localization
