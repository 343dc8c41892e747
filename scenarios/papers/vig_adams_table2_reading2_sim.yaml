# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.1, Table II ("Results from simulated and real robots forming
# coalitions for a single task"), reading 2, simulation:
# 1 foraging / cleanup (behavior-based, loosely coupled) task(s) for 12 robots; the paper allocates all of them.
#
# Reconstructed (the paper gives only the team size): 6 robots with a
# laser range finder and 6 with a camera, all with sonar and a radio (the
# kinds of section V-C); tasks as in section V-C: box pushing two laser robots
# (left/right, different robots, with radios), foraging four camera robots
# with sonar, sentry duty two laser robots at two posts. Values 10 per robot
# the task needs; cost_unused 1; k = 4 ("the maximum coalition size for all
# experiments was four"); the FTC of section V-B; the 5% window.
name: vig_adams_table2_reading2_sim
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  sonar: {rarity: 3}
  comm: {rarity: 4}
robot_types:
  laser_bot: {devices: [{kind: laser}, {kind: sonar}, {kind: comm}]}
  camera_bot: {devices: [{kind: camera}, {kind: sonar}, {kind: comm}]}
robots:
  - {id: l1, type: laser_bot}
  - {id: l2, type: laser_bot}
  - {id: l3, type: laser_bot}
  - {id: l4, type: laser_bot}
  - {id: l5, type: laser_bot}
  - {id: l6, type: laser_bot}
  - {id: c1, type: camera_bot}
  - {id: c2, type: camera_bot}
  - {id: c3, type: camera_bot}
  - {id: c4, type: camera_bot}
  - {id: c5, type: camera_bot}
  - {id: c6, type: camera_bot}
tasks:
  - id: forage1
    value: 40
    max_size: 4
    needs: [{slot: eye1, kind: camera}, {slot: eye2, kind: camera}, {slot: eye3, kind: camera}, {slot: eye4, kind: camera}]
    constraints: [{different: [eye1, eye2, eye3, eye4]}]
    robot_requires: {sonar: 1}
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
expect:
  # Table II reading 2: every task allocated, with coalitions of 4.
  - {task: forage1, size: 4}
