robot_types:
  pusher: {}
robots:
  - {id: r1, pose: [1, 1, 0]}
