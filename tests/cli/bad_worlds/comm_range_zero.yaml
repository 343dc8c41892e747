# A comm link of no reach: range is (0, 1000] m.
robot_types:
  talker: {devices: [{kind: comm, range: 0}]}
robots:
  - {id: r1, type: talker, pose: [2, 2]}
