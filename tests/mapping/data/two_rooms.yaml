# Two rooms with no door between them; the robot maps one and is carried
# into the other. The pieces never overlap: the map builder must keep them
# apart (the map is the larger piece) and say why.
format: twintag-world
version: 1
name: two-rooms
description: two closed rooms (6 x 5 m, 4.5 x 3 m L), a kidnap from one into the other
seed: 6
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0

walls:
  - {points: [[0, 0], [6, 0], [6, 5], [0, 5]], closed: true, height: 3.0}
  - {points: [[7, 0], [11.5, 0], [11.5, 3], [9, 3], [9, 4.5], [7, 4.5]], closed: true, height: 3.0}

boxes:
  - {name: press, center: [2.0, 2.0], size: [1.2, 0.8], height: 1.5, shade: 0.5}
  - {name: rack, center: [10.0, 1.5], size: [0.6, 1.0], height: 2.0, shade: 0.5}

robot:
  drive: diff
  start: [1.0, 4.0, 0.0]
  max_speed: 0.5
  corner_radius: 0.3
  path:
    - [5.0, 4.0]
    - [5.0, 1.0]
    - [1.0, 1.0]
    - [1.0, 3.5]
    - [4.5, 3.5]
    - {kidnap_to: [7.8, 0.6, 0.0], carried: 2}
    - [9.0, 0.6]
    - [11.0, 0.6]
    - [11.0, 2.5]
    - [8.0, 2.5]
    - [8.0, 4.0]

laser: {rate: 10}
