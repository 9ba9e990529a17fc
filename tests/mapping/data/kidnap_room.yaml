# An L-shaped hall with machines of different sizes; the robot is carried
# (wheels still) from the far end of its drive back to ground it has mapped,
# and drives on: the map builder must see the break, start a new piece and
# join it to the first by matching, not by the odometry across the break.
format: twintag-world
version: 1
name: kidnap-room
description: 10 x 8 m L-shaped hall, a kidnap back onto mapped ground
seed: 5
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0

walls:
  - {points: [[0, 0], [10, 0], [10, 4], [5, 4], [5, 8], [0, 8]], closed: true, height: 3.0}

boxes:
  - {name: press, center: [3.0, 2.0], size: [1.4, 0.8], height: 1.5, shade: 0.5}
  - {name: rack, center: [7.5, 2.0], size: [0.6, 1.6], height: 2.0, shade: 0.5}
  - {name: cabinet, center: [2.2, 5.5], size: [0.8, 0.8], height: 1.8, shade: 0.5}

robot:
  drive: diff
  start: [1.0, 0.8, 0.0]
  max_speed: 0.5
  corner_radius: 0.3
  path:
    - [9.0, 0.8]
    - [9.0, 3.3]
    - [4.0, 3.3]
    - [4.0, 7.2]
    - [1.0, 7.2]
    - {kidnap_to: [6.0, 3.3, 3.14159], carried: 2}  # Back into the hall's long arm.
    - [4.2, 3.3]
    - [4.2, 5.0]

laser: {rate: 10}
