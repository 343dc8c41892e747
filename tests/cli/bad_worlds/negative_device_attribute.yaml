# A resource amount below zero: the table's range for bumper push is [0, 1e9].
robot_types:
  pusher: {devices: [{kind: bumper, push: -3}]}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
