# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.2, Table III ("Results from simulated robots forming coalitions
# for multiple tasks"), reading 1: 4 box-pushing, 1 foraging and 2
# sentry-duty tasks, chosen from 40 heterogeneous simulated robots; the paper
# allocates all of them.
#
# Reconstructed (the paper gives neither the team nor the values): 40 robots
# of four types, numbered in this order: 14 with a laser (r1-r14), 6 with a
# laser and a camera (r15-r20), 12 with a camera (r21-r32) and 8 with a
# bumper only (r33-r40); all have sonar and a radio. Tasks as in section V-C:
# box pushing two laser robots (left/right, different robots, with radios),
# foraging four robots with a camera and sonar (the count the experiments
# use), sentry duty two laser robots at two posts. Values 10 per robot the
# task needs (20, 40, 20); cost_unused 1. k = 4 (section V-C.1), the FTC of
# section V-B, the 5% window.
#
# Foraging goes first (the highest value) and, the tie with the camera-only
# robots going to the lower robot numbers, takes laser-and-camera robots; the
# allocation still serves every task, as the paper reports.
name: vig_adams_table3_reading1
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  bumper: {rarity: 3}
  sonar: {rarity: 4}
  comm: {rarity: 5}
robot_types:
  laser_bot: {devices: [{kind: laser}, {kind: sonar}, {kind: comm}]}
  laser_camera_bot: {devices: [{kind: laser}, {kind: camera}, {kind: sonar}, {kind: comm}]}
  camera_bot: {devices: [{kind: camera}, {kind: sonar}, {kind: comm}]}
  bumper_bot: {devices: [{kind: bumper}, {kind: sonar}, {kind: comm}]}
robots:
  - {id: r1, type: laser_bot}
  - {id: r2, type: laser_bot}
  - {id: r3, type: laser_bot}
  - {id: r4, type: laser_bot}
  - {id: r5, type: laser_bot}
  - {id: r6, type: laser_bot}
  - {id: r7, type: laser_bot}
  - {id: r8, type: laser_bot}
  - {id: r9, type: laser_bot}
  - {id: r10, type: laser_bot}
  - {id: r11, type: laser_bot}
  - {id: r12, type: laser_bot}
  - {id: r13, type: laser_bot}
  - {id: r14, type: laser_bot}
  - {id: r15, type: laser_camera_bot}
  - {id: r16, type: laser_camera_bot}
  - {id: r17, type: laser_camera_bot}
  - {id: r18, type: laser_camera_bot}
  - {id: r19, type: laser_camera_bot}
  - {id: r20, type: laser_camera_bot}
  - {id: r21, type: camera_bot}
  - {id: r22, type: camera_bot}
  - {id: r23, type: camera_bot}
  - {id: r24, type: camera_bot}
  - {id: r25, type: camera_bot}
  - {id: r26, type: camera_bot}
  - {id: r27, type: camera_bot}
  - {id: r28, type: camera_bot}
  - {id: r29, type: camera_bot}
  - {id: r30, type: camera_bot}
  - {id: r31, type: camera_bot}
  - {id: r32, type: camera_bot}
  - {id: r33, type: bumper_bot}
  - {id: r34, type: bumper_bot}
  - {id: r35, type: bumper_bot}
  - {id: r36, type: bumper_bot}
  - {id: r37, type: bumper_bot}
  - {id: r38, type: bumper_bot}
  - {id: r39, type: bumper_bot}
  - {id: r40, type: bumper_bot}
tasks:
  - id: box1
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
  - id: box2
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
  - id: box3
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
  - id: box4
    value: 20
    max_size: 2
    needs: [{slot: left, kind: laser}, {slot: right, kind: laser}]
    constraints: [{different: [left, right]}]
    robot_requires: {comm: 1}
  - id: forage1
    value: 40
    max_size: 4
    needs: [{slot: eye1, kind: camera}, {slot: eye2, kind: camera}, {slot: eye3, kind: camera}, {slot: eye4, kind: camera}]
    constraints: [{different: [eye1, eye2, eye3, eye4]}]
    robot_requires: {sonar: 1}
  - id: sentry1
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
  - id: sentry2
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
expect:
  # Table III reading 1: N_alloc = N_tasks for every task type (4, 1, 2).
  - {task: box1, size: 2}
  - {task: box2, size: 2}
  - {task: box3, size: 2}
  - {task: box4, size: 2}
  - {task: forage1, size: 4}
  - {task: sentry1, size: 2}
  - {task: sentry2, size: 2}
  # The first foraging coalition: the lowest-numbered camera robots r15-r18.
  - {task: forage1, robots: [r15, r16, r17, r18]}
  - {total_value: 160}
