# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.1, Table II reading 2 (simulation), carried out in physics: a
# foraging task (behavior based, loosely coupled) for which four robots form
# a coalition out of twelve (Fig. 9); allocated and performed, as in the paper.
#
# Reconstructed team (as vig_adams_table2_reading2_sim.yaml, whose allocation
# this run repeats live): 6 robots with a laser range finder (l1-l6) and 6 with a camera (c1-c6), all with sonar and a radio; the tasks
# of section V-C; values 10 per robot a task needs; cost_unused 1; k = 4; the
# FTC of section V-B; the 5% window.
# Foraging: four camera robots with sonar; each random-walks until its
# camera sees a red puck, pushes it into the goal area and walks on.
#
# Reconstructed for physics (the paper gives no geometry):
# - A 7 m x 7 m arena, six red pucks (0.2 kg, 5 cm radius) spread over it, a
#   goal area of radius 0.7 m in the south-west corner; the task asks for
#   four pucks delivered within its 70 s deadline. Delivered pucks are
#   counted from the pucks' true positions (inside the goal area now, not at
#   the start).
# - Every robot has a bumper and gps (sensors only, not resources of the
#   task). The eight robots the task does not take stand idle along the
#   north wall.
# Differs: Player/Stage's foragers carried the pucks in a gripper; ours push
# them (the cleanup behaviour of the paper's real robots), which needs no
# gripper model.
name: vig_adams_table2_reading2_run
arena: {width: 7, height: 7, walls: true}
objects:
  - {id: puck1, kind: puck, shape: circle, radius: 0.05, pose: [2.5, 2.0], mass: 0.2, color_name: red}
  - {id: puck2, kind: puck, shape: circle, radius: 0.05, pose: [4.5, 1.5], mass: 0.2, color_name: red}
  - {id: puck3, kind: puck, shape: circle, radius: 0.05, pose: [5.5, 3.5], mass: 0.2, color_name: red}
  - {id: puck4, kind: puck, shape: circle, radius: 0.05, pose: [3.5, 4.0], mass: 0.2, color_name: red}
  - {id: puck5, kind: puck, shape: circle, radius: 0.05, pose: [1.5, 4.5], mass: 0.2, color_name: red}
  - {id: puck6, kind: puck, shape: circle, radius: 0.05, pose: [5.0, 5.2], mass: 0.2, color_name: red}
seed: 2
duration: 71
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  sonar: {rarity: 3}
  comm: {rarity: 4}
robot_types:
  laser_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [40, 120, 220]
    devices: [{kind: laser, fov: 180, range: 5, beams: 16, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: bumper}, {kind: gps, rate: 10}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  camera_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [150, 90, 200]
    devices: [{kind: camera, fov: 60, range: 5, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: bumper}, {kind: gps, rate: 10}]
robots:
  - {id: l1, type: laser_bot, pose: [0.60, 6.5, -1.5708]}
  - {id: l2, type: laser_bot, pose: [1.15, 6.5, -1.5708]}
  - {id: l3, type: laser_bot, pose: [1.70, 6.5, -1.5708]}
  - {id: l4, type: laser_bot, pose: [2.25, 6.5, -1.5708]}
  - {id: l5, type: laser_bot, pose: [2.80, 6.5, -1.5708]}
  - {id: l6, type: laser_bot, pose: [3.35, 6.5, -1.5708]}
  - {id: c1, type: camera_bot, pose: [1.20, 2.80, 0.3]}
  - {id: c2, type: camera_bot, pose: [3.50, 1.00, 1.2]}
  - {id: c3, type: camera_bot, pose: [5.80, 2.20, 2.5]}
  - {id: c4, type: camera_bot, pose: [3.00, 5.20, -1.0]}
  - {id: c5, type: camera_bot, pose: [4.20, 6.50, -1.5708]}
  - {id: c6, type: camera_bot, pose: [4.75, 6.50, -1.5708]}
controllers:
  default: {behavior: idle}
tasks:
  - id: forage1
    type: forage
    arrives: 0.5
    value: 40
    max_size: 4
    needs: [{slot: eye1, kind: camera}, {slot: eye2, kind: camera}, {slot: eye3, kind: camera}, {slot: eye4, kind: camera}]
    constraints: [{different: [eye1, eye2, eye3, eye4]}]
    robot_requires: {sonar: 1}
    goal: [1.0, 1.0]
    radius: 0.7
    count: 4
    color: red
    numbers: {speed: 0.5, push_speed: 0.35}
    deadline: 70
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
render: {width: 560, height: 560, snapshot_every: 10, fov: false, sight_lines: false}
expect:
  # Table II reading 2: the one task allocated to a coalition of four, formed live.
  - {task: forage1, robots: [c1, c2, c3, c4]}
  # Carried out: four pucks in the goal area (counted from their poses)
  # within the deadline.
  - {task: forage1, outcome: succeeded}
  - {task: forage1, measured: {delivered: {min: 4}, elapsed: {max: 70}}}
