objects:
  - {id: puck1, kind: puck, shape: circle, radius: 0, pose: [2, 8]}
