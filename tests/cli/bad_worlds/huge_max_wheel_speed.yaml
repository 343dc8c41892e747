# A wheel speed of 1e308 m/s made every pose NaN.
robot_types:
  pusher: {body: {max_wheel_speed: 1e308}}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
