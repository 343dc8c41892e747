# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.1, Table II reading 1 (simulation), carried out in physics:
# four box-pushing tasks (synchronized, tightly coupled) for ten robots;
# every task allocated and performed, as in the paper (Fig. 6).
#
# Reconstructed team (as vig_adams_table2_reading1_sim.yaml, whose allocation
# this run repeats live): 8 robots with a laser range finder (l1-l8) and 2 with a camera (c1, c2), all with sonar and a radio; the tasks
# of section V-C; values 10 per robot a task needs; cost_unused 1; k = 4; the
# FTC of section V-B; the 5% window.
# Box pushing: two laser robots (slots left/right on different robots, with
# radios) push a large box one metre in a straight line.
#
# Reconstructed for physics (the paper gives no geometry):
# - Four 1 m x 1 m crates of 15 kg, floor friction 0.25: 36.8 N, more than
#   one robot's 25 N of traction and less than two robots' (worlds/README.md),
#   so each box really needs its two-robot coalition. Each is pushed 1 m
#   north; rotation bounded by 10 degrees.
# - Each robot carries a bumper, gps and a fiducial sensor that reads the
#   crates' markers (sensors only: not resources of the tasks, as in the
#   allocation file). Vig-Adams does not weigh distance, so the coalitions
#   are the lowest-numbered pairs (box1: l1, l2; ...); each pair starts
#   south of its crate so that the coalitions need not cross the arena.
# - An 8 m x 8 m arena, the tasks arriving at t = 0.5 s. The pushers aim
#   0.15 m past the metre (margin: their own progress counts from the first
#   bump, before the crate yields); the crate's real displacement is judged.
# Differs: no VFH navigation (the pushers drive straight to their places:
# nothing lies between), and no SLAM (gps).
name: vig_adams_table2_reading1_run
arena: {width: 8, height: 8, walls: true}
objects:
  - {id: crate1, kind: box, shape: box, size: [1.0, 1.0], pose: [2.0, 2.6, 0], mass: 15, friction: 0.25, color_name: orange, fiducial: 101}
  - {id: crate2, kind: box, shape: box, size: [1.0, 1.0], pose: [6.0, 2.6, 0], mass: 15, friction: 0.25, color_name: yellow, fiducial: 102}
  - {id: crate3, kind: box, shape: box, size: [1.0, 1.0], pose: [2.0, 5.8, 0], mass: 15, friction: 0.25, color_name: cyan, fiducial: 103}
  - {id: crate4, kind: box, shape: box, size: [1.0, 1.0], pose: [6.0, 5.8, 0], mass: 15, friction: 0.25, color_name: magenta, fiducial: 104}
seed: 5
duration: 16
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  sonar: {rarity: 3}
  comm: {rarity: 4}
robot_types:
  laser_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [40, 120, 220]
    devices: [{kind: laser, fov: 180, range: 5, beams: 16, rate: 10}, {kind: sonar, range: 3, rate: 10}, {kind: comm}, {kind: bumper}, {kind: gps, rate: 10}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  camera_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [150, 90, 200]
    devices: [{kind: camera, fov: 60, range: 5, rate: 10}, {kind: sonar, range: 3, rate: 10}, {kind: comm}, {kind: bumper}, {kind: gps, rate: 10}]
robots:
  - {id: l1, type: laser_bot, pose: [2.35, 1.00, 1.5708]}
  - {id: l2, type: laser_bot, pose: [1.65, 1.00, 1.5708]}
  - {id: l3, type: laser_bot, pose: [6.35, 1.00, 1.5708]}
  - {id: l4, type: laser_bot, pose: [5.65, 1.00, 1.5708]}
  - {id: l5, type: laser_bot, pose: [2.35, 4.20, 1.5708]}
  - {id: l6, type: laser_bot, pose: [1.65, 4.20, 1.5708]}
  - {id: l7, type: laser_bot, pose: [6.35, 4.20, 1.5708]}
  - {id: l8, type: laser_bot, pose: [5.65, 4.20, 1.5708]}
  - {id: c1, type: camera_bot, pose: [7.4, 4.2, 3.1416]}
  - {id: c2, type: camera_bot, pose: [0.6, 4.2, 0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: box1
    type: box_push
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
    target: crate1
    distance: 1.0
    direction: [0, 1]
    numbers: {margin: 0.15}
    deadline: 15
  - id: box2
    type: box_push
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
    target: crate2
    distance: 1.0
    direction: [0, 1]
    numbers: {margin: 0.15}
    deadline: 15
  - id: box3
    type: box_push
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
    target: crate3
    distance: 1.0
    direction: [0, 1]
    numbers: {margin: 0.15}
    deadline: 15
  - id: box4
    type: box_push
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
    target: crate4
    distance: 1.0
    direction: [0, 1]
    numbers: {margin: 0.15}
    deadline: 15
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
render: {width: 640, height: 640, snapshots_at: [8], fov: false, sight_lines: false}
expect:
  # Table II reading 1: N_alloc = N_tasks = 4, coalitions of two, formed live.
  - {task: box1, robots: [l1, l2]}
  - {task: box2, robots: [l3, l4]}
  - {task: box3, robots: [l5, l6]}
  - {task: box4, robots: [l7, l8]}
  # Carried out: each crate moved at least 1 m, turning less than 10 degrees.
  - {task: box1, outcome: succeeded}
  - {task: box1, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box2, outcome: succeeded}
  - {task: box2, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box3, outcome: succeeded}
  - {task: box3, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box4, outcome: succeeded}
  - {task: box4, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
