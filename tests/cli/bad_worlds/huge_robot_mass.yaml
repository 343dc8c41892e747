# A robot of 1e308 kg made every pose NaN.
robot_types:
  pusher: {body: {mass: 1e308}}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
