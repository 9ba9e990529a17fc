# The paper's distance experiment (Section 4.4): one wall with a tag pair;
# the robot stops facing it with the camera 5, 4, 3, 2 and 1 m from the wall,
# and repeats the sequence.
format: twintag-world
version: 1
name: distance
description: single- vs dual-tag stability at 1-5 m
seed: 1
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.5

walls:
  - {points: [[-1, -5], [9, -5], [9, 5], [-1, 5]], closed: true, height: 3.5}

boxes:
  # The wall panel; its front face is at x = 0.15, tags 2 mm proud of it.
  - name: wall-panel
    center: [0.0, 0.0]
    size: [0.3, 6.0]
    height: 3.0
    shade: 0.55
    tags: [{face: front, ids: [20, 21], offsets: [-0.3, 0.3], height: 0.45}]

robot:
  drive: diff
  start: [6.3, 0.0, 3.14159265]
  max_speed: 0.5
  repeat: 3
  # Robot x = wall face (0.152) + camera offset (0.15) + distance.
  path:
    - {to: [5.302, 0.0], yaw_deg: 180, stop: 4}
    - {to: [4.302, 0.0], yaw_deg: 180, stop: 4}
    - {to: [3.302, 0.0], yaw_deg: 180, stop: 4}
    - {to: [2.302, 0.0], yaw_deg: 180, stop: 4}
    - {to: [1.302, 0.0], yaw_deg: 180, stop: 4}
    - {to: [6.3, 0.0], yaw_deg: 180}

laser: {rate: 12.5, base_from_laser: [0.2, 0.0, 0.0], height: 0.3}
camera: {rate: 5, position: [0.15, 0.0, 0.45]}

variants:
  fast:
    robot: {repeat: 1}
    camera: {rate: 2}
