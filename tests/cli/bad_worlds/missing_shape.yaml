objects:
  - {id: box1, size: [0.5, 0.5], pose: [5, 5]}
