objects:
  - {id: ball, kind: sphere, shape: circle, radius: 0.1, pose: [2, 2]}
