# A 10 m x 10 m walled arena: three obstacles, a crate one default robot
# cannot push alone (36.8 N of ground friction against 25 N of traction) but
# two can, a light box one robot can push (14.7 N), and colored pucks to
# forage. Keys and units: worlds/README.md.
name: arena_10x10
arena: {width: 10, height: 10, walls: true, wall_thickness: 0.1}
physics: {time_step: 0.0166667, velocity_iterations: 8, position_iterations: 3}
obstacles:
  - {id: pillar, shape: box, size: [1, 0.5], pose: [3, 3, 0]}
  - {id: rock, shape: circle, radius: 0.3, pose: [6, 2]}
  - {id: wedge, shape: polygon, vertices: [[0, 0], [1, 0], [0, 1]], pose: [7, 7, 0]}
objects:
  # 0.25 * 15 kg * 9.81 m/s^2 = 36.8 N: more than one robot's 25 N, less than two.
  - {id: crate1, kind: box, shape: box, size: [1.0, 1.0], pose: [5, 5, 0], mass: 15, friction: 0.25,
     color: [200, 140, 60], color_name: orange, fiducial: 101}
  # 0.5 * 3 kg * 9.81 m/s^2 = 14.7 N: one robot pushes it.
  - {id: box2, kind: box, shape: box, size: [0.4, 0.4], pose: [2, 6, 0], mass: 3, friction: 0.5,
     color: yellow}
  - {id: puck1, kind: puck, shape: circle, radius: 0.05, pose: [2, 8], mass: 0.2, color_name: red}
  - {id: puck2, kind: puck, shape: circle, radius: 0.05, pose: [8, 3], mass: 0.2, color_name: green}
  - {id: puck3, kind: puck, shape: circle, radius: 0.05, pose: [8.5, 8.5], mass: 0.2, color_name: blue}
robot_types:
  pusher:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [40, 120, 220]
    devices:
      - {kind: bumper, push: 12}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}
  watcher:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: purple
    devices:
      - {kind: laser, fov: 270, range: 8, beams: 16, rate: 10}
      - {kind: camera, fov: 60, range: 6, rate: 10}
robots:
  - {id: r1, type: pusher, pose: [1.0, 2.0, 0.0], group: [m2_1, m3_1], fiducial: 1}
  - {id: r2, type: pusher, pose: [1.0, 2.6, 0.0], group: [m2_1, m3_1], fiducial: 2}
  - {id: w1, type: watcher, pose: [1.0, 4.0, 0.0], group: [m2_2, m3_1], fiducial: 3}
