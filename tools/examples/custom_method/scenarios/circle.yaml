# Robot a drives a circle with this project's own controller (circle,
# extensions.h); b stands by. The run is compared with the committed
# reference run in reference/circle (trajectories.csv and events.jsonl of
# `my_coalesce run scenarios/circle.yaml`): CTest's example.circle passes
# while the controller behaves as it did, and example.circle_drifted shows
# the first divergence when it is changed (CUSTOM_METHOD_DRIFT=1).
name: circle
world: {arena: {width: 6, height: 4}}
seed: 3
duration: 3
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}]
robots:
  - {id: a, type: bot, pose: [2.0, 1.5, 0.0]}
  - {id: b, type: bot, pose: [4.5, 3.0, 1.0]}
controllers:
  a: {behavior: circle, speed: 0.3, turn: 0.1}
expect:
  - {robot: b, distance: {max: 0.01}}
  - reference: {dir: reference/circle, pose_tolerance: 0.0001, time_tolerance: 0.02}
