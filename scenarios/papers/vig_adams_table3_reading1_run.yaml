# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.2, Table III reading 1, carried out in physics: 4 box-pushing,
# 1 foraging and 2 sentry-duty tasks in one arena at once, the coalitions
# chosen from 40 heterogeneous robots (Fig. 11 shows reading 1's mix); every
# task allocated and performed, as in the paper.
#
# The team, tasks and method are those of vig_adams_table3_reading1.yaml
# (whose one-shot allocation this run repeats live): r1-r14 laser, r15-r20
# laser and camera, r21-r32 camera, r33-r40 bumper only; all with sonar and
# a radio. Box pushing: two laser robots (left/right on different robots,
# with radios); foraging: four camera robots with sonar; sentry duty: two
# laser robots at two posts. Values 10 per robot a task needs (20, 40, 20),
# cost_unused 1, k = 4, the FTC of section V-B, the 5% window.
#
# Reconstructed for physics (the paper gives no geometry):
# - worlds/vig_adams_multitask.yaml: a 16 m x 12 m hall; the crates (36.8 N
#   of friction: each needs its two pushers) along the south, pushed 1 m
#   north (the pushers aim 0.15 m past the metre: their own progress counts
#   from the first bump); two walled foraging rooms in the north-west and north-centre,
#   five red pucks each, a goal area (radius 0.7 m) in each room's corner,
#   three pucks to deliver per task; the sentry duty in the open north-east,
#   two watched areas (radius 1 m) by the north wall, two posts each.
# - Every robot also carries a bumper, gps and a fiducial sensor that reads
#   the crates' markers (sensors only: none of the tasks asks for them).
# - Vig-Adams does not weigh distance, so each coalition is the
#   lowest-numbered robots that fit (the allocation file's result); each
#   starts near its task: pushers south of their crate, foragers in their
#   room, sentries south of their posts. The robots no task takes stand
#   idle along the south wall.
# - Two intruders i1, i2 (bodies without devices: no method can take them,
#   they are not part of the 40-robot team) walk into the watched areas by
#   the scenario's script, from t = 12 s and t = 14 s, at 0.3 m/s for 5 s.
# Differs: Player/Stage's foragers carried pucks in a gripper, ours push
# them; no VFH or SLAM (straight drives on gps; the rooms' walls keep the
# random-walking foragers away from the other tasks).
# The benchmark's headline: this run must stay above 20x real time without
# video (coalesce run FILE --quiet; summary.json timing.real_time_factor).
name: vig_adams_table3_reading1_run
world: worlds/vig_adams_multitask.yaml
seed: 6
duration: 45
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  bumper: {rarity: 3}
  sonar: {rarity: 4}
  comm: {rarity: 5}
robot_types:
  laser_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [40, 120, 220]
    devices: [{kind: laser, fov: 180, range: 5, beams: 16, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: gps, rate: 10}, {kind: bumper}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  laser_camera_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [60, 170, 200]
    devices: [{kind: laser, fov: 180, range: 5, beams: 16, rate: 10}, {kind: camera, fov: 60, range: 5, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: gps, rate: 10}, {kind: bumper}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  camera_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [150, 90, 200]
    devices: [{kind: camera, fov: 60, range: 5, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: gps, rate: 10}, {kind: bumper}]
  bumper_bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: [120, 120, 120]
    devices: [{kind: bumper}, {kind: sonar, count: 8, range: 3, rate: 10}, {kind: comm}, {kind: gps, rate: 10}]
  intruder:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices: []
robots:
  - {id: r1, type: laser_bot, pose: [2.85, 1.60, 1.5708]}
  - {id: r2, type: laser_bot, pose: [2.15, 1.60, 1.5708]}
  - {id: r3, type: laser_bot, pose: [6.85, 1.60, 1.5708]}
  - {id: r4, type: laser_bot, pose: [6.15, 1.60, 1.5708]}
  - {id: r5, type: laser_bot, pose: [10.85, 1.60, 1.5708]}
  - {id: r6, type: laser_bot, pose: [10.15, 1.60, 1.5708]}
  - {id: r7, type: laser_bot, pose: [14.35, 1.60, 1.5708]}
  - {id: r8, type: laser_bot, pose: [13.65, 1.60, 1.5708]}
  - {id: r9, type: laser_bot, pose: [11.80, 7.20, 1.5708]}
  - {id: r10, type: laser_bot, pose: [13.20, 7.20, 1.5708]}
  - {id: r11, type: laser_bot, pose: [14.20, 7.20, 1.5708]}
  - {id: r12, type: laser_bot, pose: [15.40, 7.20, 1.5708]}
  - {id: r13, type: laser_bot, pose: [0.50, 0.45, 1.5708]}
  - {id: r14, type: laser_bot, pose: [1.00, 0.45, 1.5708]}
  - {id: r15, type: laser_camera_bot, pose: [1.20, 7.30, 1.5708]}
  - {id: r16, type: laser_camera_bot, pose: [2.60, 7.00, 1.5708]}
  - {id: r17, type: laser_camera_bot, pose: [4.00, 7.30, 1.5708]}
  - {id: r18, type: laser_camera_bot, pose: [3.00, 9.60, 0.0]}
  - {id: r19, type: laser_camera_bot, pose: [1.50, 0.45, 1.5708]}
  - {id: r20, type: laser_camera_bot, pose: [2.00, 0.45, 1.5708]}
  - {id: r21, type: camera_bot, pose: [2.50, 0.45, 1.5708]}
  - {id: r22, type: camera_bot, pose: [3.00, 0.45, 1.5708]}
  - {id: r23, type: camera_bot, pose: [3.50, 0.45, 1.5708]}
  - {id: r24, type: camera_bot, pose: [4.00, 0.45, 1.5708]}
  - {id: r25, type: camera_bot, pose: [4.50, 0.45, 1.5708]}
  - {id: r26, type: camera_bot, pose: [5.00, 0.45, 1.5708]}
  - {id: r27, type: camera_bot, pose: [5.50, 0.45, 1.5708]}
  - {id: r28, type: camera_bot, pose: [6.00, 0.45, 1.5708]}
  - {id: r29, type: camera_bot, pose: [6.50, 0.45, 1.5708]}
  - {id: r30, type: camera_bot, pose: [7.00, 0.45, 1.5708]}
  - {id: r31, type: camera_bot, pose: [7.50, 0.45, 1.5708]}
  - {id: r32, type: camera_bot, pose: [8.00, 0.45, 1.5708]}
  - {id: r33, type: bumper_bot, pose: [8.50, 0.45, 1.5708]}
  - {id: r34, type: bumper_bot, pose: [9.00, 0.45, 1.5708]}
  - {id: r35, type: bumper_bot, pose: [9.50, 0.45, 1.5708]}
  - {id: r36, type: bumper_bot, pose: [10.00, 0.45, 1.5708]}
  - {id: r37, type: bumper_bot, pose: [10.50, 0.45, 1.5708]}
  - {id: r38, type: bumper_bot, pose: [11.00, 0.45, 1.5708]}
  - {id: r39, type: bumper_bot, pose: [11.50, 0.45, 1.5708]}
  - {id: r40, type: bumper_bot, pose: [12.00, 0.45, 1.5708]}
  - {id: i1, type: intruder, pose: [11.4, 11.0, 0]}
  - {id: i2, type: intruder, pose: [15.6, 11.5, 3.1416]}
controllers:
  default: {behavior: idle}
script:
  - {robot: i1, at: 12, left: 0.3, right: 0.3}
  - {robot: i1, at: 17, left: 0, right: 0}
  - {robot: i2, at: 14, left: 0.3, right: 0.3}
  - {robot: i2, at: 19, left: 0, right: 0}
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
    deadline: 30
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
    deadline: 30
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
    deadline: 30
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
    deadline: 30
  - id: forage1
    type: forage
    arrives: 0.5
    value: 40
    max_size: 4
    needs: [{slot: eye1, kind: camera}, {slot: eye2, kind: camera}, {slot: eye3, kind: camera}, {slot: eye4, kind: camera}]
    constraints: [{different: [eye1, eye2, eye3, eye4]}]
    robot_requires: {sonar: 1}
    goal: [1.0, 11.0]
    radius: 0.7
    count: 3
    color: red
    numbers: {speed: 0.5, push_speed: 0.35}
    deadline: 44
  - id: sentry1
    type: sentry
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
    place: [12.5, 10.8]
    radius: 1.0
    posts: [[11.8, 8.6], [13.2, 8.6]]
    target: i1
    deadline: 30
  - id: sentry2
    type: sentry
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
    place: [14.8, 10.6]
    radius: 1.0
    posts: [[14.2, 8.6], [15.4, 8.6]]
    target: i2
    deadline: 30
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
render: {width: 800, height: 600, snapshots_at: [10, 20], fov: false, sight_lines: false}
expect:
  # Table III reading 1: N_alloc = N_tasks (4, 1, 2), coalitions formed live.
  - {task: box1, robots: [r1, r2]}
  - {task: box2, robots: [r3, r4]}
  - {task: box3, robots: [r5, r6]}
  - {task: box4, robots: [r7, r8]}
  - {task: forage1, robots: [r15, r16, r17, r18]}
  - {task: sentry1, robots: [r9, r10]}
  - {task: sentry2, robots: [r11, r12]}
  - {total_value: 160}
  # Carried out: crates moved >= 1 m turning < 10 degrees; three pucks in each goal
  # area (counted from their poses); each intruder reported within 3 s of its first move.
  - {task: box1, outcome: succeeded}
  - {task: box1, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box2, outcome: succeeded}
  - {task: box2, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box3, outcome: succeeded}
  - {task: box3, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: box4, outcome: succeeded}
  - {task: box4, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {task: forage1, outcome: succeeded}
  - {task: forage1, measured: {delivered: {min: 3}, elapsed: {max: 44}}}
  - {task: sentry1, outcome: succeeded}
  - {task: sentry1, measured: {detection_time: {min: 0, max: 3}, detection_error: {max: 0.6}}}
  - {task: sentry2, outcome: succeeded}
  - {task: sentry2, measured: {detection_time: {min: 0, max: 3}, detection_error: {max: 0.6}}}
