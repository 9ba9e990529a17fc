format: twintag-world
version: 1
# The fault scenarios of bench/faults: an L-shaped room (no symmetry), two tag
# pairs seen from two stops, a single tag 9 beside pair 1-2 (bench/faults
# moves it in the database: a false positive at a wrong place), and a robot
# that is carried from one stop to the other again and again (10 kidnaps). The
# `hour` variant drives the loop for an hour at 12.5 Hz, LiDAR only.
name: faults
tags: {family: tag36h11, size: 0.16}
walls: [{points: [[0, 0], [10, 0], [10, 6], [5, 6], [5, 9], [0, 9]], closed: true, height: 3}]
boxes:
  - {name: a, center: [4, 3], size: [0.4, 1.6], height: 1.5,
     tags: [{face: back, ids: [1, 2], offsets: [-0.3, 0.3], height: 0.6},
            {face: back, ids: [9], offsets: [0.65], height: 0.6}]}
  - {name: b, center: [8, 4.5], size: [1.0, 0.4], height: 1.5,
     tags: [{face: right, ids: [3, 4], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: clutter, center: [2, 7], size: [1, 1], height: 1}
  - {name: pillar, center: [7, 1.5], size: [0.3, 0.3], height: 3}
robot:
  drive: diff
  start: [1.5, 3.0, 0.0]
  max_speed: 0.5
  repeat: 5
  path:
    - {to: [2.5, 3.0], yaw_deg: 0, stop: 3}
    - [2.5, 1.2]
    - {kidnap_to: [8.5, 1.2, 1.5708], carried: 1}
    - {to: [8.5, 2.4], yaw_deg: 90, stop: 3}
    - [8.5, 1.2]
    - {kidnap_to: [1.5, 3.0, 0.0], carried: 1}
laser: {rate: 12.5}
camera: {rate: 3}
variants:
  hour:
    robot:
      start: [1.5, 1.0, 0.0]
      repeat: 77
      path:
        - [8.5, 1.0]
        - [8.5, 2.6]
        - [4.5, 2.6]
        - [4.5, 5.0]
        - [1.5, 5.0]
        - [1.5, 1.0]
    camera: {enabled: false}
