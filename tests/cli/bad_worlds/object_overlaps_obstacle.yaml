obstacles:
  - {id: pillar, shape: box, size: [1, 0.5], pose: [3, 3, 0]}
objects:
  - {id: crate1, shape: box, size: [0.8, 0.8], pose: [3.6, 3.3, 0], mass: 15}
