format: twintag-tagdb
version: 1
frame: map
family: tag36h11
tags:
  - {id: 1, size: 1, position: [0, 0, 0], orientation: [0, 0, 0, 1]}
pairs: [[1, 1.5]]
