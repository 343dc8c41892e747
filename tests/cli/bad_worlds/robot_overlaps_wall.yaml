arena: {width: 10, height: 10}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [0.1, 5, 0]}
