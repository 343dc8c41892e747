# Accepted at load, then the run failed building the sensors (exit 3).
robot_types:
  scout: {devices: [{kind: laser, fov: 180, range: 4, beams: 1e7}]}
robots:
  - {id: r1, type: scout, pose: [2, 2]}
