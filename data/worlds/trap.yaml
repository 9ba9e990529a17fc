# The paper's trap case: a rectangle bounded by identical boxes, laid out with
# 180-degree symmetry and a regular spacing, so LiDAR-only global
# localization has several equally good answers. Three boxes carry tag pairs.
format: twintag-world
version: 1
name: trap
description: 12 x 8 m ring of identical boxes inside a symmetric hall
seed: 1
tags: {family: tag36h11, size: 0.16}
ceiling_height: 4.0

walls:
  - {points: [[0, 0], [16, 0], [16, 12], [0, 12]], closed: true, height: 4.0}

boxes:
  # Bottom and top rows (long side along x).
  - {name: b1, center: [4, 2], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: b2, center: [6, 2], size: [1.2, 0.8], height: 1.2, shade: 0.5,
     tags: [{face: left, ids: [10, 11], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: b3, center: [8, 2], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: b4, center: [10, 2], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: b5, center: [12, 2], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: t1, center: [4, 10], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: t2, center: [6, 10], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: t3, center: [8, 10], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  - {name: t4, center: [10, 10], size: [1.2, 0.8], height: 1.2, shade: 0.5,
     tags: [{face: right, ids: [12, 13], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: t5, center: [12, 10], size: [1.2, 0.8], height: 1.2, shade: 0.5}
  # Left and right columns (long side along y).
  - {name: l1, center: [2.5, 4], size: [0.8, 1.2], height: 1.2, shade: 0.5}
  - {name: l2, center: [2.5, 6], size: [0.8, 1.2], height: 1.2, shade: 0.5}
  - {name: l3, center: [2.5, 8], size: [0.8, 1.2], height: 1.2, shade: 0.5}
  - {name: r1, center: [13.5, 4], size: [0.8, 1.2], height: 1.2, shade: 0.5}
  - {name: r2, center: [13.5, 6], size: [0.8, 1.2], height: 1.2, shade: 0.5,
     tags: [{face: back, ids: [14, 15], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: r3, center: [13.5, 8], size: [0.8, 1.2], height: 1.2, shade: 0.5}

robot:
  drive: omni
  start: [4.0, 4.0, 0.0]
  max_speed: 0.5
  corner_radius: 0.4
  path:
    - {to: [6.0, 4.0], yaw_deg: -90, stop: 3}    # Faces tags 10, 11.
    - [11.5, 4.0]
    - {to: [11.5, 6.0], yaw_deg: 0, stop: 3}     # Faces tags 14, 15.
    - [11.5, 8.0]
    - {to: [10.0, 8.0], yaw_deg: 90, stop: 3}    # Faces tags 12, 13.
    - [4.5, 8.0]
    - {kidnap_to: [11.5, 8.0, 3.14159], carried: 3}  # Carried to the mirror image of where it was.
    - [5.0, 8.0]
    - [4.5, 5.0]
    - {to: [6.0, 4.0], yaw_deg: -90, stop: 3}

laser: {rate: 12.5, base_from_laser: [0.0, 0.0, 0.0], height: 0.3}
camera: {rate: 3, position: [0.15, 0.0, 0.45]}

variants:
  fast:
    robot:
      path:
        - {to: [6.0, 4.0], yaw_deg: -90, stop: 2}
        - [11.5, 4.0]
        - {to: [11.5, 6.0], yaw_deg: 0, stop: 2}
    camera: {rate: 2}
