obstacles:
  - {id: pillar, shape: box, size: [1, 0.5], pose: [3, 3, 0], color: [300, 10, 10]}
