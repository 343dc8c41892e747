obstacles:
  - {id: wedge, shape: triangle, size: [1, 1], pose: [3, 3]}
