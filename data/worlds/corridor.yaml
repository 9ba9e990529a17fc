# A long corridor where a 2D LiDAR cannot tell how far along it the robot is:
# 50 x 2.4 m of plain wall, a 12 m laser (a factory safety scanner's range),
# one door niche half way, and tag pairs only on the two end walls. Between
# 12 m from one end and 12 m from the other, only odometry and the filter
# know the position along the corridor; across it and in yaw the walls do.
format: twintag-world
version: 1
name: corridor
description: 50 x 2.4 m corridor, 12 m laser, tag pairs only at its ends
seed: 1
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0

walls:
  # The niche: 1.2 m wide, 0.4 m deep, on the north wall at x = 25.
  - {points: [[0, 0], [50, 0], [50, 2.4], [25.6, 2.4], [25.6, 2.8], [24.4, 2.8], [24.4, 2.4], [0, 2.4]],
     closed: true, height: 3.0, shade: 0.65}

boxes:
  # End-wall panels; the tags face down the corridor.
  - {name: west-panel, center: [0.1, 1.2], size: [0.2, 1.6], height: 2.0, shade: 0.5,
     tags: [{face: front, ids: [30, 31], offsets: [-0.3, 0.3], height: 0.45}]}
  - {name: east-panel, center: [49.9, 1.2], size: [0.2, 1.6], height: 2.0, shade: 0.5,
     tags: [{face: back, ids: [32, 33], offsets: [-0.3, 0.3], height: 0.45}]}

robot:
  drive: diff
  start: [3.0, 1.2, 3.14159265]
  max_speed: 0.8
  max_yaw_rate: 0.8
  path:
    - {to: [2.5, 1.2], yaw_deg: 180, stop: 2}   # Faces tags 30, 31.
    - [47.0, 1.2]
    - {to: [47.5, 1.2], yaw_deg: 0, stop: 2}    # Faces tags 32, 33.
    - [3.0, 1.2]
    - {to: [2.5, 1.2], yaw_deg: 180, stop: 2}

laser: {rate: 12.5, base_from_laser: [0.2, 0.0, 0.0], height: 0.3, fov_deg: 270, increment_deg: 0.5,
        range_min: 0.05, range_max: 12.0, range_noise: 0.01}
odometry: {rate: 50}
camera: {rate: 3, position: [0.15, 0.0, 0.45]}

variants:
  # One way along the corridor.
  fast:
    robot:
      path:
        - {to: [2.5, 1.2], yaw_deg: 180, stop: 2}
        - [47.0, 1.2]
        - {to: [47.5, 1.2], yaw_deg: 0, stop: 2}
    camera: {rate: 2}
