# The paper's Fig. 10 case: more than two tags in view. Four tags in a row on
# one wall (neighbours are pairs); the robot stops facing them from 1.5 to
# 3.5 m and from both sides, so the least-squares fit over all tags in view
# can be compared with each pair alone on the same images.
format: twintag-world
version: 1
name: multitag
description: four tags in a row, seen together from 1.5-3.5 m
seed: 1
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.5

walls:
  - {points: [[-1, -5], [8, -5], [8, 5], [-1, 5]], closed: true, height: 3.5}

boxes:
  # The wall panel; its front face is at x = 0.15, tags 2 mm proud of it.
  - name: wall-panel
    center: [0.0, 0.0]
    size: [0.3, 6.0]
    height: 3.0
    shade: 0.55
    tags: [{face: front, ids: [30, 31, 32, 33], offsets: [-0.6, -0.2, 0.2, 0.6], height: 0.45}]
  - {name: crate, center: [5.5, 3.0], size: [1.0, 1.0], height: 1.0, shade: 0.4}

robot:
  drive: diff
  start: [5.0, 0.0, 3.14159265]
  max_speed: 0.5
  # Robot x = wall face (0.152) + camera offset (0.15) + distance.
  path:
    - {to: [3.802, 0.0], yaw_deg: 180, stop: 4}
    - {to: [2.802, 0.8], yaw_deg: 195, stop: 4}
    - {to: [2.802, -0.8], yaw_deg: 165, stop: 4}
    - {to: [1.802, 0.0], yaw_deg: 180, stop: 4}
    - {to: [2.302, 0.5], yaw_deg: 190, stop: 4}
    - {to: [5.0, 0.0], yaw_deg: 180}

laser: {rate: 12.5, base_from_laser: [0.2, 0.0, 0.0], height: 0.3}
camera: {rate: 5, position: [0.15, 0.0, 0.45]}

variants:
  fast:
    robot:
      path:
        - {to: [3.802, 0.0], yaw_deg: 180, stop: 3}
        - {to: [2.802, 0.8], yaw_deg: 195, stop: 3}
        - {to: [1.802, 0.0], yaw_deg: 180, stop: 3}
    camera: {rate: 3}
