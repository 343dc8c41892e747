# The multi-task arena of Vig and Adams' Table III runs
# (scenarios/papers/vig_adams_table3_reading*_run.yaml): a 16 m x 12 m hall.
# South: four heavy crates to push north (1 m x 1 m, 15 kg, floor friction
# 0.25: 36.8 N, more than one robot's 25 N of traction, less than two).
# North: interior walls make two foraging rooms (west, centre), each with
# red pucks and a goal area in its north-west corner, and leave the
# north-east open for sentry duty. Keys and units: worlds/README.md.
name: vig_adams_multitask
arena: {width: 16, height: 12, walls: true}
physics: {time_step: 0.0166667, velocity_iterations: 8, position_iterations: 3}
obstacles:
  - {id: north_wall, shape: box, size: [11.0, 0.1], pose: [5.5, 6.5, 0]}
  - {id: room_wall, shape: box, size: [0.1, 5.45], pose: [5.5, 9.275, 0]}
  - {id: east_wall, shape: box, size: [0.1, 5.45], pose: [11.0, 9.275, 0]}
objects:
  - {id: crate1, kind: box, shape: box, size: [1.0, 1.0], pose: [2.5, 3.2, 0], mass: 15, friction: 0.25, color_name: orange, fiducial: 101}
  - {id: crate2, kind: box, shape: box, size: [1.0, 1.0], pose: [6.5, 3.2, 0], mass: 15, friction: 0.25, color_name: yellow, fiducial: 102}
  - {id: crate3, kind: box, shape: box, size: [1.0, 1.0], pose: [10.5, 3.2, 0], mass: 15, friction: 0.25, color_name: cyan, fiducial: 103}
  - {id: crate4, kind: box, shape: box, size: [1.0, 1.0], pose: [14.0, 3.2, 0], mass: 15, friction: 0.25, color_name: magenta, fiducial: 104}
  - {id: puck1_1, kind: puck, shape: circle, radius: 0.05, pose: [2.4, 9.2], mass: 0.2, color_name: red}
  - {id: puck1_2, kind: puck, shape: circle, radius: 0.05, pose: [4.2, 8.0], mass: 0.2, color_name: red}
  - {id: puck1_3, kind: puck, shape: circle, radius: 0.05, pose: [4.5, 10.6], mass: 0.2, color_name: red}
  - {id: puck1_4, kind: puck, shape: circle, radius: 0.05, pose: [1.8, 7.6], mass: 0.2, color_name: red}
  - {id: puck1_5, kind: puck, shape: circle, radius: 0.05, pose: [3.3, 11.2], mass: 0.2, color_name: red}
  - {id: puck2_1, kind: puck, shape: circle, radius: 0.05, pose: [7.9, 9.2], mass: 0.2, color_name: red}
  - {id: puck2_2, kind: puck, shape: circle, radius: 0.05, pose: [9.7, 8.0], mass: 0.2, color_name: red}
  - {id: puck2_3, kind: puck, shape: circle, radius: 0.05, pose: [10.0, 10.6], mass: 0.2, color_name: red}
  - {id: puck2_4, kind: puck, shape: circle, radius: 0.05, pose: [7.3, 7.6], mass: 0.2, color_name: red}
  - {id: puck2_5, kind: puck, shape: circle, radius: 0.05, pose: [8.8, 11.2], mass: 0.2, color_name: red}
