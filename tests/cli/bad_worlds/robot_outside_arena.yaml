arena: {width: 10, height: 10}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [12, 3, 0]}
