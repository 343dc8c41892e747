# A scripted robot drives 0.6 m east; the other stays. No tasks.
name: two_robots
world: {arena: {width: 6, height: 4}}
seed: 3
duration: 3
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [3.0, 2.5, 1.0]}
script:
  - {robot: a, at: 0, left: 0.3, right: 0.3}
  - {robot: a, at: 2, left: 0, right: 0}
expect:
  - {robot: a, position: [1.6, 1.0], within: 0.1}
  - {robot: b, distance: {max: 0.01}}
