robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [1, 1, 0]}
  - {id: r1, type: pusher, pose: [3, 1, 0]}
