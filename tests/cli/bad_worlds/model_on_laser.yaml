# Only a camera has a model: a laser's readings have one computation.
robot_types:
  scout:
    devices:
      - {kind: laser, model: rendered}
robots:
  - {id: r1, type: scout, pose: [2, 2]}
