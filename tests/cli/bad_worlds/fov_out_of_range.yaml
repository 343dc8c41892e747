# Accepted at load, then the run failed building the sensors (exit 3).
robot_types:
  scout: {devices: [{kind: fiducial, fov: 400, range: 4}]}
robots:
  - {id: r1, type: scout, pose: [2, 2]}
