obstacles:
  - {id: wall1, shape: box, size: [.inf, 1], pose: [5, 5]}
