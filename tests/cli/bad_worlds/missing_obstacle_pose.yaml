obstacles:
  - id: pillar
    shape: box
    size: [1, 0.5]
