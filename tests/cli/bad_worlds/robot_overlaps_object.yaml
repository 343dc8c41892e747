objects:
  - {id: crate1, shape: box, size: [0.8, 0.8], pose: [5, 5, 0.3], mass: 15}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [4.45, 5, 0]}
