# The faults world's room and stops, twice: an L-shaped room, a robot
# carried (wheels still) between a west and an east stop that never drive
# into each other. From far off the room looks nearly the same turned half
# round: a west view of the east stop's scans fits at 0.64-0.81, while the
# rays pass through walls the map is sure of or return from its free floor
# (14-31% of them; a right place: 1%). The map builder must not join such a
# place: each stop's pieces join each other, and the other stop's pieces are
# joined right or kept apart.
format: twintag-world
version: 1
name: two-stops
description: 10 x 9 m L-shaped room, a robot carried between two stops
seed: 1
walls: [{points: [[0, 0], [10, 0], [10, 6], [5, 6], [5, 9], [0, 9]], closed: true, height: 3}]
boxes:
  - {name: a, center: [4, 3], size: [0.4, 1.6], height: 1.5}
  - {name: b, center: [8, 4.5], size: [1.0, 0.4], height: 1.5}
  - {name: clutter, center: [2, 7], size: [1, 1], height: 1}
  - {name: pillar, center: [7, 1.5], size: [0.3, 0.3], height: 3}
robot:
  drive: diff
  start: [1.5, 3.0, 0.0]
  max_speed: 0.5
  path:  # The faults world's loop twice, ending at the east stop (a carry at the very end is never confirmed).
    - {to: [2.5, 3.0], yaw_deg: 0, stop: 3}
    - [2.5, 1.2]
    - {kidnap_to: [8.5, 1.2, 1.5708], carried: 1}
    - {to: [8.5, 2.4], yaw_deg: 90, stop: 3}
    - [8.5, 1.2]
    - {kidnap_to: [1.5, 3.0, 0.0], carried: 1}
    - {to: [2.5, 3.0], yaw_deg: 0, stop: 3}
    - [2.5, 1.2]
    - {kidnap_to: [8.5, 1.2, 1.5708], carried: 1}
    - {to: [8.5, 2.4], yaw_deg: 90, stop: 3}
    - [8.5, 1.2]
laser: {rate: 12.5}
camera: {enabled: false}
