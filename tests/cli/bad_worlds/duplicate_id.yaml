obstacles:
  - {id: pillar, shape: box, size: [1, 0.5], pose: [3, 3, 0]}
objects:
  - {id: pillar, shape: box, size: [0.5, 0.5], pose: [6, 6], mass: 3}
