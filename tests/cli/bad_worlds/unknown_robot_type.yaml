robot_types:
  pusher: {}
robots:
  - {id: r1, type: watcher, pose: [1, 1, 0]}
