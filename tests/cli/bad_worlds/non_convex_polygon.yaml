obstacles:
  - id: arrow
    shape: polygon
    vertices: [[0, 0], [2, 0], [1, 0.3], [1, 2]]
    pose: [4, 4, 0]
