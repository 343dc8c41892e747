objects:
  - {id: puck1, kind: puck, shape: circle, radius: 0.05, pose: [2, 8]}
  - {id: puck2, kind: puck, shape: circle, radius: 0.05, pose: [2.09, 8]}
