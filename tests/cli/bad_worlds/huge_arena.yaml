# A side of 1e308 m overflowed Box2D's floats (b2IsValid aborted).
arena: {width: 1e308, height: 10}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
