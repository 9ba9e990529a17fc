# `twintag validate --options data/params/validate.yaml`: the check limits,
# here at their defaults (localization/include/twintag/localization/validation.h).
# Unknown keys are errors.

# tags_on_boundary: a tag's centre (in the floor plane) within this of an occupied cell.
max_wall_distance_m: 0.10
# tags_face_free_space: free cells this far in front of each tag, along its normal...
free_probe_m: 0.30
# ...and the normal at most this far off horizontal.
max_normal_tilt_deg: 20.0
# pairs: the dual-tag baseline in the floor plane, and one planar face.
pair_min_distance_m: 0.15
pair_max_distance_m: 1.0
pair_max_angle_deg: 10.0
pair_max_offset_m: 0.05
# covariances: largest 1-sigma axis of each tag's position and rotation.
max_position_sigma_m: 0.01
max_rotation_sigma_deg: 2.0
# stored_reprojection and dataset_reprojection: per-tag corner RMS.
max_reprojection_rms_px: 1.5
