# Two rooms joined by a door, mirror images of each other but for what stands
# in them. The map builder test cuts a few seconds out of the recording while
# the robot drives through the door, the odometry running on: after the gap
# the scans see a room the submaps hardly saw, a misfit but not a kidnap.
format: twintag-world
version: 1
name: door-rooms
description: two 6 x 5 m rooms, a 1.2 m door between them
seed: 7
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0

walls:
  - {points: [[6, 2.9], [6, 5], [0, 5], [0, 0], [6, 0], [6, 1.7]], height: 3.0}
  - {points: [[6, 2.9], [6, 5], [12, 5], [12, 0], [6, 0], [6, 1.7]], height: 3.0}

boxes:
  - {name: press, center: [2.0, 3.2], size: [1.2, 0.8], height: 1.5, shade: 0.5}
  - {name: cabinet, center: [4.2, 1.2], size: [0.6, 0.6], height: 1.8, shade: 0.5}
  - {name: rack, center: [9.5, 3.6], size: [0.6, 1.4], height: 2.0, shade: 0.5}
  - {name: crate, center: [8.2, 1.6], size: [0.8, 0.5], height: 1.2, shade: 0.5}

robot:
  drive: diff
  start: [1.0, 1.2, 0.0]
  max_speed: 0.5
  corner_radius: 0.3
  path:
    - [3.0, 1.2]
    - [3.0, 4.3]
    - [1.0, 4.3]
    - [1.0, 2.3]
    - [10.8, 2.3]
    - [10.8, 0.8]
    - [7.0, 0.8]

laser: {rate: 10}
