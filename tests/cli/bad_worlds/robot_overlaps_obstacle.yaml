obstacles:
  - {id: rock, shape: circle, radius: 0.3, pose: [6, 2]}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [5.6, 2, 0]}
