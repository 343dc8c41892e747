# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.2, Table IV ("Results from real world robots forming coalitions
# for multiple tasks"), reading 1: 2 box-pushing, 1 cleanup and 2
# sentry-duty tasks; the paper allocates 2, 1 and 2 of them.
#
# The team of section V-C.2: 13 Pioneer DX robots, eight with laser range
# finders and five with cameras (read as disjoint: 8 + 5 = 13); every Pioneer
# has a sonar ring and a radio. The tasks as section V-C describes them:
# - box pushing: two robots, each with a laser (and communication), on
#   either side of the box: slots left/right, different robots;
# - cleanup: four robots (the count the experiments use), each with a camera
#   and sonar: four camera slots on four different robots;
# - sentry duty: two robots with lasers at two posts: different robots.
# k = 4 ("the maximum coalition size for all experiments was four"), FTC of
# section V-B (eq. 20-21, w1 = w2 = 0.5, lambda = 0.5), the 5% window.
#
# Reconstructed (not stated in the paper): task values, 10 per robot the
# task needs (box pushing and sentry duty 20, cleanup 40); cost_unused 1 per
# unit of over-supplied required capability. Ties go to the lower task index
# and the lower robot numbers.
name: vig_adams_table4_reading1
resource_space:
  laser: {rarity: 1}
  camera: {rarity: 2}
  sonar: {rarity: 3}
  comm: {rarity: 4}
robot_types:
  laser_pioneer: {devices: [{kind: laser}, {kind: sonar}, {kind: comm}]}
  camera_pioneer: {devices: [{kind: camera}, {kind: sonar}, {kind: comm}]}
robots:
  - {id: l1, type: laser_pioneer}
  - {id: l2, type: laser_pioneer}
  - {id: l3, type: laser_pioneer}
  - {id: l4, type: laser_pioneer}
  - {id: l5, type: laser_pioneer}
  - {id: l6, type: laser_pioneer}
  - {id: l7, type: laser_pioneer}
  - {id: l8, type: laser_pioneer}
  - {id: c1, type: camera_pioneer}
  - {id: c2, type: camera_pioneer}
  - {id: c3, type: camera_pioneer}
  - {id: c4, type: camera_pioneer}
  - {id: c5, type: camera_pioneer}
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
  - id: cleanup1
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
  # Table IV reading 1: N_alloc box-pushing 2, cleanup 1, sentry duty 2 (paper); the formulas give the same.
  - {task: box1, size: 2}
  - {task: box2, size: 2}
  - {task: cleanup1, size: 4}
  - {task: sentry1, size: 2}
  - {task: sentry2, size: 2}
  - {total_value: 120}
