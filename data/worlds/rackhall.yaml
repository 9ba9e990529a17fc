# Where the scan repeats itself: a warehouse of five identical pallet rows,
# 28 m long, each a run of identical 1.2 x 1.1 m pallets at a 1.5 m pitch
# (0.3 m gaps), aisles 2.5 m wide, a 12 m laser. Along an aisle the scan
# looks the same every 1.5 m; a scan match that slips by one pitch fits as
# well as the right one. Tag pairs on the west ends of rows 2 and 4 only.
format: twintag-world
version: 1
name: rackhall
description: 36 x 19.4 m hall, five identical pallet rows at a 1.5 m pitch, 12 m laser
seed: 1
tags: {family: tag36h11, size: 0.16}
ceiling_height: 6.0
floor: {shade: 0.4}

walls:
  - {points: [[0, 0], [36, 0], [36, 19.4], [0, 19.4]], closed: true, height: 6.0, shade: 0.7}

boxes:
  - {name: r1-p01, center: [4.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p02, center: [6.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p03, center: [7.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p04, center: [9.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p05, center: [10.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p06, center: [12.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p07, center: [13.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p08, center: [15.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p09, center: [16.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p10, center: [18.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p11, center: [19.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p12, center: [21.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p13, center: [22.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p14, center: [24.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p15, center: [25.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p16, center: [27.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p17, center: [28.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p18, center: [30.10, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r1-p19, center: [31.60, 2.50], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p01, center: [4.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5, tags: [{face: back, ids: [42, 43], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: r2-p02, center: [6.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p03, center: [7.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p04, center: [9.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p05, center: [10.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p06, center: [12.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p07, center: [13.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p08, center: [15.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p09, center: [16.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p10, center: [18.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p11, center: [19.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p12, center: [21.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p13, center: [22.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p14, center: [24.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p15, center: [25.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p16, center: [27.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p17, center: [28.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p18, center: [30.10, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r2-p19, center: [31.60, 6.10], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p01, center: [4.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p02, center: [6.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p03, center: [7.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p04, center: [9.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p05, center: [10.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p06, center: [12.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p07, center: [13.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p08, center: [15.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p09, center: [16.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p10, center: [18.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p11, center: [19.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p12, center: [21.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p13, center: [22.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p14, center: [24.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p15, center: [25.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p16, center: [27.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p17, center: [28.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p18, center: [30.10, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r3-p19, center: [31.60, 9.70], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p01, center: [4.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5, tags: [{face: back, ids: [46, 47], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: r4-p02, center: [6.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p03, center: [7.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p04, center: [9.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p05, center: [10.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p06, center: [12.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p07, center: [13.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p08, center: [15.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p09, center: [16.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p10, center: [18.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p11, center: [19.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p12, center: [21.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p13, center: [22.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p14, center: [24.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p15, center: [25.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p16, center: [27.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p17, center: [28.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p18, center: [30.10, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r4-p19, center: [31.60, 13.30], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p01, center: [4.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p02, center: [6.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p03, center: [7.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p04, center: [9.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p05, center: [10.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p06, center: [12.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p07, center: [13.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p08, center: [15.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p09, center: [16.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p10, center: [18.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p11, center: [19.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p12, center: [21.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p13, center: [22.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p14, center: [24.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p15, center: [25.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p16, center: [27.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p17, center: [28.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p18, center: [30.10, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}
  - {name: r5-p19, center: [31.60, 16.90], size: [1.2, 1.1], height: 1.0, shade: 0.5}

robot:
  drive: diff
  start: [1.5, 6.1, 0.0]
  max_speed: 0.8
  max_yaw_rate: 0.8
  path:
    - {to: [2.0, 6.1], yaw_deg: 0, stop: 2}     # Faces tags 42, 43 (row 2's west end).
    - [2.0, 4.3]
    - [34.0, 4.3]                               # Aisle 1, east.
    - [34.0, 11.5]
    - [2.0, 11.5]                               # Aisle 3, west.
    - [2.0, 13.3]
    - {to: [2.0, 13.3], yaw_deg: 0, stop: 2}    # Faces tags 46, 47 (row 4's west end).
    - [2.0, 15.1]
    - [34.0, 15.1]                              # Aisle 4, east.
    - [34.0, 7.9]
    - [2.0, 7.9]                                # Aisle 2, west.
    - {to: [2.0, 6.1], yaw_deg: 0, stop: 2}

laser: {rate: 12.5, base_from_laser: [0.2, 0.0, 0.0], height: 0.3, fov_deg: 270, increment_deg: 0.5,
        range_min: 0.05, range_max: 12.0, range_noise: 0.01}
odometry: {rate: 50}
camera: {rate: 3, position: [0.15, 0.0, 0.45]}

variants:
  # Aisle 1 east, the turn north through the east cross aisle, into aisle 3.
  fast:
    robot:
      path:
        - {to: [2.0, 6.1], yaw_deg: 0, stop: 2}
        - [2.0, 4.3]
        - [34.0, 4.3]
        - [34.0, 11.5]
        - [26.0, 11.5]
    camera: {rate: 2}
