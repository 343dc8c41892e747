# A traction force of 1e308 N made every pose NaN.
robot_types:
  pusher: {body: {max_force: 1e308}}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
