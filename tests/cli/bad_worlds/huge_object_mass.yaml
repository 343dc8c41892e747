# A mass of 1e308 was read as inf by the engine and accepted.
objects:
  - {id: box1, shape: box, size: [0.5, 0.5], pose: [5, 5], mass: 1e308}
