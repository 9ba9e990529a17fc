format: twintag-world
version: 1
name: w
robot: {start: [0, 0, 0], path: [[1, 0]]}
boxes:
  - {center: [3, 0], size: [1, 1], tags: [{face: front, ids: [0, 1], offsets: [0]}]}
