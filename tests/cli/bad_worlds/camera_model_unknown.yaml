# A camera's model is geometric (the default) or rendered (from pixels).
robot_types:
  scout:
    devices:
      - {kind: camera, fov: 60, model: raytraced}
robots:
  - {id: r1, type: scout, pose: [2, 2]}
