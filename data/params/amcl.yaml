# AMCL parameters for `twintag localize --params`, in nav2's amcl.yaml layout:
# any nav2 amcl file is accepted as it is (ROS plumbing keys are ignored).
# The values below are twintag's defaults; docs/localization.md explains each.
amcl:
  ros__parameters:
    min_particles: 500
    max_particles: 2000
    pf_err: 0.05
    pf_z: 0.99
    alpha1: 0.2
    alpha2: 0.2
    alpha3: 0.2
    alpha4: 0.2
    alpha5: 0.2
    laser_model_type: "likelihood_field"
    z_hit: 0.5
    z_short: 0.05
    z_max: 0.05
    z_rand: 0.5
    sigma_hit: 0.2
    lambda_short: 0.1
    laser_likelihood_max_dist: 2.0
    laser_max_range: -1.0
    laser_min_range: -1.0
    max_beams: 60
    update_min_d: 0.25
    update_min_a: 0.2
    resample_interval: 1
    recovery_alpha_slow: 0.001
    recovery_alpha_fast: 0.1
    initial_cov_xx: 0.25
    initial_cov_yy: 0.25
    initial_cov_aa: 0.0685
    # robot_model_type: "nav2_amcl::DifferentialMotionModel"  # default: the dataset's drive
    twintag:
      resample_ess_fraction: 0.5
      tag_init_particles: 300
      tag_init_min_sigma_xy: 0.03
      tag_init_min_sigma_yaw: 0.01
      gate_hit_distance: 0.15
      gate_min_fit: 0.6
      tag_conflict_distance: 0.5
      tag_conflict_yaw: 0.35
      gate_fit_margin: 0.05
      lost_var_xy: 0.25
      lost_var_yaw: 0.25
      lost_cluster_weight: 0.5
      lost_fit: 0.5
      lost_fit_scans: 5
      doubtful_sigma: 0.1
      converged_var_xy: 0.1
      converged_var_yaw: 0.05
      converged_cluster_weight: 0.8
      refine_estimate: true
      refine_sigma: 0.05
      refine_max_beams: 180
      refine_point_sigma: 0.012
      refine_constrained_sigma: 0.012
      degraded_sigma: 0.025
      lidar_relocalization: false
      learn_odometry_scale: true
      learn_odometry_noise: true
      odometry_scale_prior_m: 20.0
      odometry_scale_sigma: 0.01
      # odometry_scale (1) and the odometry's noise (odometry_along_sigma,
      # odometry_lateral_sigma, odometry_yaw_sigma_per_m,
      # odometry_yaw_sigma_per_rad) default to the map folder's odometry.yaml;
      # a key given here overrides it.
