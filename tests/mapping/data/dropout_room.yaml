# An 8 x 6 m room with two boxes, recorded by a laser that loses 1% of its
# beams (no return): the free-space policy's test world. A no-return beam must
# not put an obstacle anywhere or clear space through the boxes or the walls.
format: twintag-world
version: 1
name: dropout-room
description: 8 x 6 m room, two boxes, 1% no-return beams
seed: 3
tags: {family: tag36h11, size: 0.16}
ceiling_height: 3.0

walls:
  - {points: [[0, 0], [8, 0], [8, 6], [0, 6]], closed: true, height: 3.0}

boxes:
  - {name: machine, center: [3.0, 3.2], size: [1.4, 1.0], height: 1.5, shade: 0.5}
  - {name: rack, center: [6.2, 4.6], size: [0.8, 1.6], height: 2.0, shade: 0.5}

robot:
  drive: diff
  start: [1.0, 1.0, 0.0]
  max_speed: 0.5
  corner_radius: 0.3
  path:
    - [7.0, 1.0]
    - [7.0, 2.8]
    - [5.0, 2.8]
    - [5.0, 5.2]
    - [1.0, 5.2]
    - [1.0, 1.2]

laser: {rate: 10, no_return_probability: 0.01}
