objects:
  - {id: chip, shape: box, size: [0.02, 0.5], pose: [5, 5]}
