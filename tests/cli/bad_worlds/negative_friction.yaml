objects:
  - {id: box1, shape: box, size: [0.5, 0.5], pose: [5, 5], mass: 3, friction: -0.1}
