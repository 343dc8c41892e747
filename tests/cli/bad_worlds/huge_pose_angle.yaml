# Box2D keeps angles in floats: 1e308 became inf and tripped b2IsValid.
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [2, 2, 1e308]}
