# The localizer's parameters in nav2's amcl.yaml layout, each at its default
# (written by `twintag params --yaml` from the one parameter table;
# docs/parameters.md explains each). `twintag localize --params` and the
# nodes read it; any nav2 amcl file is accepted as it is.
amcl:
  ros__parameters:
    min_particles: 500  # fewest particles the KLD sampling keeps
    max_particles: 2000  # most particles
    pf_err: 0.05  # KLD bound on the error of the sampled distribution
    pf_z: 0.99  # KLD: used as the normal quantile itself, as nav2 does
    alpha1: 0.2  # rotation noise from rotation
    alpha2: 0.2  # rotation noise from translation
    alpha3: 0.2  # translation noise from translation
    alpha4: 0.2  # translation noise from rotation
    alpha5: 0.2  # strafe noise (omnidirectional only)
    laser_model_type: "likelihood_field"  # the laser's sensor model
    z_hit: 0.5  # weight of the hit component
    z_short: 0.05  # weight of the short component (beam model)
    z_max: 0.05  # weight of the max-range component (beam model)
    z_rand: 0.5  # weight of the random component
    sigma_hit: 0.2  # standard deviation of a hit (m)
    lambda_short: 0.1  # decay of the short component (1/m)
    laser_likelihood_max_dist: 2.0  # the distance field's clamp (m)
    laser_max_range: -1.0  # -1: the sensor's range_max (m)
    laser_min_range: -1.0  # -1: the sensor's range_min (m)
    max_beams: 60  # beams the sensor model evaluates per scan
    update_min_d: 0.25  # travel before a filter update (m)
    update_min_a: 0.2  # turn before a filter update (rad)
    resample_interval: 1  # filter updates between resamplings
    recovery_alpha_slow: 0.001  # slow average of the weights for random injection (nav2: 0, no recovery)
    recovery_alpha_fast: 0.1  # fast average of the weights for random injection (nav2: 0)
    # robot_model_type: "nav2_amcl::DifferentialMotionModel"  # default: the dataset's drive; the drive's motion model
    initial_cov_xx: 0.25  # initial cloud's x variance (a given pose) (m^2)
    initial_cov_yy: 0.25  # initial cloud's y variance (m^2)
    initial_cov_aa: 0.0685  # initial cloud's yaw variance (rad^2)
    twintag:
      resample_ess_fraction: 0.5  # resample only when the effective sample size falls below this share (1: always)
      tag_init_particles: 300  # particles drawn around a tag fix
      tag_init_min_sigma_xy: 0.03  # floor added to a fix's position sigma (m)
      tag_init_min_sigma_yaw: 0.01  # floor added to a fix's yaw sigma (rad)
      gate_hit_distance: 0.15  # a beam end this close to a wall counts as fitting (the LiDAR gate, the score) (m)
      gate_min_fit: 0.6  # share of beams a tag fix must fit to be taken
      tag_conflict_distance: 0.5  # a fix this far from the tracked estimate is a conflict (m)
      tag_conflict_yaw: 0.35  # a fix this far off in yaw is a conflict (rad)
      gate_fit_margin: 0.05  # a conflicting fix wins if the scan fits it at least as well, minus this
      lost_var_xy: 0.25  # lost when var_x + var_y exceeds this (m^2)
      lost_var_yaw: 0.25  # lost when the yaw variance exceeds this (rad^2)
      lost_cluster_weight: 0.5  # lost when the best cluster's share of the weight falls below this
      lost_fit: 0.5  # a scan fitting the estimate worse than this is doubtful
      lost_fit_scans: 5  # lost after this many such scans in a row
      doubtful_sigma: 0.1  # doubtful while the position sigma (major axis) exceeds this; 0: never (m)
      converged_var_xy: 0.1  # a global start tracks once var_x + var_y is below (m^2)
      converged_var_yaw: 0.05  # ... and the yaw variance below this (rad^2)
      converged_cluster_weight: 0.8  # ... and the best cluster holds this share
      refine_estimate: true  # refine the estimate against the map on every scan
      refine_sigma: 0.05  # the refinement's prior around the filter's estimate (m)
      refine_max_beams: 180  # beams the refinement uses
      refine_point_sigma: 0.012  # the refinement's effective per-point noise (m)
      refine_constrained_sigma: 0.012  # a direction the refinement pins better than this is taken from the scan (m)
      degraded_sigma: 0.025  # degraded while the weakest direction's sigma exceeds this (a corridor) (m)
      lidar_relocalization: false  # without a camera: let the LiDAR leave lost
      # odometry_scale: 1.0  # default: the map folder's odometry.yaml, else 1; the odometry's distance scale
      learn_odometry_scale: true  # go on learning the scale from the scans
      learn_odometry_noise: true  # learn the odometry's noise on the way when nothing gives it
      odometry_scale_prior_m: 20.0  # what odometry_scale is worth, in metres of learnt segments (m)
      odometry_scale_sigma: 0.01  # the scale's standard deviation before the scans teach it
      # odometry_along_sigma: 0.0  # default: the map folder's odometry.yaml; the odometry's noise along its travel (given: > 0) (m/sqrt(m))
      # odometry_lateral_sigma: 0.0  # default: the map folder's odometry.yaml; ... across its travel (m/sqrt(m))
      # odometry_yaw_sigma_per_m: 0.0  # default: the map folder's odometry.yaml; ... in yaw per metre (rad/sqrt(m))
      # odometry_yaw_sigma_per_rad: 0.0  # default: the map folder's odometry.yaml; ... in yaw per radian (rad/sqrt(rad))
    # The node's own (twintag_localizer; no meaning to `twintag localize`):
    # global_frame_id: "map"  # the map frame
    # odom_frame_id: "odom"  # the odometry frame
    # base_frame_id: "base_link"  # the robot's base frame
    # tf_broadcast: true  # publish map -> odom
    # transform_tolerance: 0.1  # map -> odom is stamped this far ahead (s)
    # use_map_topic: false  # take the map from the map topic, not map_yaml
    # first_map_only: false  # keep the first map received
    # map_yaml: ""  # the map to load and serve (map_server's map.yaml)
    # tag_db: ""  # the tag database; empty: LiDAR only
    # image_transport: "raw"  # how images arrive
    # pose_file: ""  # where the last pose is kept across restarts; empty: not kept
    # save_pose_rate: 0.5  # the pose file is rewritten at most this often (Hz)
    # pose_file_min_fit: -1.0  # the first scan must fit the saved pose this well (< 0: gate_min_fit)
    # global_tag_max_age: 2.0  # global localization starts at once from a tag pair this recent (s)
    # global_tag_wait: 3.0  # ... else waits this long for one before a uniform cloud (s)
    # initial_pose_x: 0.0  # default: unset: the tags or the pose file; start here (any of the three given) (m)
    # initial_pose_y: 0.0  # default: unset
    # initial_pose_a: 0.0  # default: unset
    # seed: 1  # the filter's random seed
    # tag_decimate: 1.0  # the tag detector's quad_decimate
    # tag_upsample: 1  # 2: search a 2x enlarged image too (small tags)
    # tag_noise_scale: 1.0  # the tag measurement model's pixel noise times this
    # tag_min_position_sigma: 0.00002  # floor of a tag position's sigma (m)
