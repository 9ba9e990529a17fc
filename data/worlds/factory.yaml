# The paper's factory case: a production line of distinct machines, each with
# a tag pair on its front, and a loop through the hall. Stops P1, P3 and P5
# face machines from the south aisle (dual-tag start-up points).
format: twintag-world
version: 1
name: factory
description: 30 x 16 m hall, five machines in a line, racks along the north wall
seed: 1
tags: {family: tag36h11, size: 0.16, margin: 0.01}
ceiling_height: 5.0
floor: {shade: 0.38}

walls:
  - {points: [[0, 0], [30, 0], [30, 16], [0, 16]], closed: true, height: 5.0, shade: 0.7}

boxes:
  # The production line; fronts (box -y, face "right") face the south aisle.
  - name: press
    center: [5.0, 9.0]
    size: [2.6, 1.8]
    height: 2.4
    shade: 0.33
    tags: [{face: right, ids: [0, 1], offsets: [-0.4, 0.4], height: 0.6}]
  - name: cnc
    center: [9.6, 9.2]
    size: [2.0, 2.2]
    height: 2.0
    shade: 0.55
    tags: [{face: right, ids: [2, 3], offsets: [-0.35, 0.35], height: 0.6}]
  - name: robot-cell
    center: [14.0, 9.0]
    size: [3.0, 1.8]
    height: 2.2
    shade: 0.45
    tags: [{face: right, ids: [4, 5], offsets: [-0.45, 0.45], height: 0.6}]
  - name: oven
    center: [19.2, 9.5]
    size: [2.4, 2.6]
    height: 2.6
    shade: 0.28
    tags: [{face: right, ids: [6, 7], offsets: [-0.4, 0.4], height: 0.6}]
  - name: packer
    center: [24.2, 9.0]
    size: [2.8, 1.6]
    height: 1.8
    shade: 0.6
    tags: [{face: right, ids: [8, 9], offsets: [-0.4, 0.4], height: 0.6}]
  # Racks along the north wall, a pillar row and a control cabinet.
  - {name: rack-1, center: [6.0, 15.2], size: [6.0, 1.0], height: 3.0, shade: 0.5}
  - {name: rack-2, center: [15.0, 15.2], size: [7.0, 1.0], height: 3.0, shade: 0.5}
  - {name: rack-3, center: [24.0, 15.2], size: [6.0, 1.0], height: 3.0, shade: 0.5}
  - {name: pillar-1, center: [10.0, 2.0], size: [0.4, 0.4], height: 5.0, shade: 0.75}
  - {name: pillar-2, center: [20.0, 2.0], size: [0.4, 0.4], height: 5.0, shade: 0.75}
  - {name: cabinet, center: [29.4, 6.0], size: [0.8, 1.6], height: 2.0, shade: 0.4}

polygons:
  # Pallets on the floor, below the scan plane: the camera sees them, the LiDAR does not.
  - {points: [[1.0, 1.0], [2.2, 1.0], [2.2, 2.0], [1.0, 2.0]], height: 0.15, shade: 0.55}
  - {points: [[26.0, 1.0], [27.2, 1.0], [27.2, 2.0], [26.0, 2.0]], height: 0.15, shade: 0.55}

robot:
  drive: diff
  start: [2.5, 5.5, 0.0]
  max_speed: 0.6
  max_yaw_rate: 0.8
  path:
    - {to: [5.0, 5.5], yaw_deg: 90, stop: 3}     # P1: press
    - {to: [9.6, 5.5], yaw_deg: 90, stop: 2}     # P2: cnc
    - {to: [14.0, 5.5], yaw_deg: 90, stop: 3}    # P3: robot cell
    - {to: [19.2, 5.5], yaw_deg: 90, stop: 2}    # P4: oven
    - {to: [24.2, 5.5], yaw_deg: 90, stop: 3}    # P5: packer
    - [27.5, 5.5]
    - [27.5, 12.5]
    - [2.5, 12.5]
    - [2.5, 5.5]
    - {to: [4.0, 5.5], yaw_deg: 0}

laser: {rate: 12.5, base_from_laser: [0.2, 0.0, 0.0], height: 0.3, fov_deg: 270, increment_deg: 0.5,
        range_min: 0.05, range_max: 30.0, range_noise: 0.01}
odometry: {rate: 50}
camera: {rate: 3, width: 1280, height: 720, diagonal_fov_deg: 78, position: [0.15, 0.0, 0.45]}

variants:
  # A short run for tests: P1 to P3 only, fewer images.
  fast:
    robot:
      path:
        - {to: [5.0, 5.5], yaw_deg: 90, stop: 2}
        - {to: [9.6, 5.5], yaw_deg: 90, stop: 1}
        - {to: [14.0, 5.5], yaw_deg: 90, stop: 2}
    camera: {rate: 2}
