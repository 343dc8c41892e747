obstacles:
  - {id: rock, shape: circle, size: [1, 1], pose: [3, 3]}
