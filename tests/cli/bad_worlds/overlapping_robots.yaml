robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [2, 2, 0]}
  - {id: r2, type: pusher, pose: [2.3, 2, 0]}
