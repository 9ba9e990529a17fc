format: twintag-world
version: 1
name: node-test
description: a 10 x 8 m room with two tag pairs; a kidnap between them
seed: 3
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0
walls:
  - {points: [[0, 0], [10, 0], [10, 8], [0, 8]], closed: true, height: 3.0}
boxes:
  - {name: a, center: [3.0, 2.0], size: [1.2, 0.8], height: 1.2, shade: 0.5,
     tags: [{face: left, ids: [1, 2], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: b, center: [8.0, 5.0], size: [0.8, 1.2], height: 1.2, shade: 0.5,
     tags: [{face: back, ids: [3, 4], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: c, center: [5.0, 6.8], size: [1.0, 1.0], height: 1.2, shade: 0.4}
  - {name: d, center: [1.2, 6.0], size: [0.6, 1.5], height: 1.2, shade: 0.6}
  - {name: e, center: [7.5, 1.5], size: [0.5, 0.5], height: 1.2, shade: 0.6}
robot:
  drive: omni
  start: [3.0, 4.5, -1.5708]
  max_speed: 0.5
  path:
    - {to: [3.0, 4.0], yaw_deg: -90, stop: 2}
    - [5.0, 4.0]
    - [5.0, 3.0]
    - {kidnap_to: [6.0, 5.0, 3.1416], carried: 2}
    - {to: [6.0, 4.9], yaw_deg: 0, stop: 3}
    - [6.0, 3.5]
laser: {rate: 12.5, base_from_laser: [0.0, 0.0, 0.0], height: 0.3}
camera: {rate: 3, position: [0.15, 0.0, 0.45]}
