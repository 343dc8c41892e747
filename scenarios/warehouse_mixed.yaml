# One task, every method (issue 9): a mixed warehouse that no paper has, with
# every task declared once by its type and numbers, no `needs:` written. The
# roles of each type (behaviors/task_roles.cc) give the needs, CSP slots,
# requirement vectors and schemas each method reads (allocation/task_views.h):
#  - push_light: a 3 kg tote one pusher moves (14.7 N of friction against 25 N
#    of traction), announced at 1 s;
#  - push_heavy: a 15 kg crate two pushers move (36.8 N against 2 x 25 N),
#    announced at 6 s, after the light push took one pusher;
#  - gather: two scouts find the red puck with their cameras and push it into
#    the goal area;
#  - watch: two guards take the posts and watch with their lasers for the
#    walker, who starts at 14 s.
# Ten robots of four types, a pusher and a scout to spare: pushers see a box
# by fiducial, scouts by camera, guards have lasers and tell each other where
# they stand (comm), the walker has no device (no method can take it). The
# same file runs under every registered method (tests/CMakeLists.txt:
# scenario_methods.warehouse_mixed.<method>), each judged by what happened
# in the world; tools/bench/results/methods.txt has the matrix.
name: warehouse_mixed
world:
  arena: {width: 12, height: 10}
  objects:
    - {id: tote, kind: box, shape: box, size: [0.5, 0.5], pose: [4, 2.5, 0], mass: 3, friction: 0.5,
       color: [230, 180, 40], color_name: yellow, fiducial: 201}
    - {id: crate, kind: box, shape: box, size: [1.0, 1.0], pose: [5, 5.5, 0], mass: 15, friction: 0.25,
       color: [200, 140, 60], color_name: orange, fiducial: 202}
    - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [9.5, 4.0], mass: 0.2, color_name: red}
seed: 4
duration: 70
robot_types:
  pusher:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [40, 120, 220]
    devices:
      - {kind: bumper, push: 12}
      - {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}
      - {kind: gps, rate: 10}
      - {kind: comm, range: 12}
  scout:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [0, 158, 115]
    devices:
      - {kind: bumper}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: comm, range: 12}
  guard:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: purple
    devices:
      - {kind: laser, fov: 180, range: 6, beams: 61, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
      - {kind: comm, range: 12}   # guards tell each other where they stand: a moving teammate is no intruder
  walker:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices: []   # an intruder no method can take (scenarios/README.md)
robots:
  - {id: p1, type: pusher, pose: [1.5, 2.5, 0.0]}
  - {id: p2, type: pusher, pose: [1.5, 5.0, 0.0]}
  - {id: p3, type: pusher, pose: [1.5, 6.2, 0.0]}
  - {id: p4, type: pusher, pose: [1.0, 9.0, 0.0]}
  - {id: s1, type: scout, pose: [8.0, 1.0, 1.57]}
  - {id: s2, type: scout, pose: [9.5, 1.0, 1.57]}
  - {id: g1, type: guard, pose: [7.0, 6.8, 1.57]}
  - {id: g2, type: guard, pose: [9.5, 6.8, 1.57]}
  - {id: s3, type: scout, pose: [6.5, 1.0, 1.57]}
  - {id: x, type: walker, pose: [9.2, 9.6, 3.14]}
controllers:
  default: {behavior: idle}
script:
  - {robot: x, at: 14, left: 0.3, right: 0.3}
  - {robot: x, at: 17, left: 0, right: 0}
tasks:
  - {id: push_light, type: box_push, arrives: 1, value: 30, target: tote, distance: 1.0, direction: [1, 0],
     deadline: 40, numbers: {pushers: 1}}
  - {id: push_heavy, type: box_push, arrives: 6, value: 100, target: crate, distance: 1.0, direction: [1, 0],
     deadline: 45, numbers: {pushers: 2}}
  - {id: gather, type: forage, arrives: 0.5, value: 20, goal: [11.0, 1.0], radius: 0.8, count: 1, color: red,
     deadline: 65, numbers: {foragers: 2}}
  - {id: watch, type: sentry, arrives: 0.5, value: 10, posts: [[8.0, 8.3], [10.5, 8.3]], target: x, deadline: 25,
     numbers: {heading: 1.57}}
allocation: {method: vig-adams}
render: {snapshot_every: 10}
expect:
  - {task: push_light, outcome: succeeded}
  - {task: push_heavy, outcome: succeeded}
  - {task: gather, outcome: succeeded}
  - {task: watch, outcome: succeeded}
  - {object: tote, displacement: {min: 1.0}}
  - {object: crate, displacement: {min: 1.0}}
