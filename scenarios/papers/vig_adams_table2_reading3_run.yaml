# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-C.1, Table II reading 3 (simulation), carried out in physics:
# two sentry-duty tasks (semi-synchronized, intermediate coupling), each
# taken by a coalition of two out of nine robots (Fig. 10); both allocated
# and performed, as in the paper.
#
# Reconstructed team (as vig_adams_table2_reading3_sim.yaml, whose allocation
# this run repeats live): 5 robots with a laser range finder (l1-l5) and 4 with a camera (c1-c4), all with sonar and a radio; the tasks
# of section V-C; values 10 per robot a task needs; cost_unused 1; k = 4; the
# FTC of section V-B; the 5% window.
# Sentry duty: two laser robots go to fixed posts and watch an area for
# motion with their lasers.
#
# Reconstructed for physics (the paper gives no geometry):
# - An 8 m x 8 m arena with two watched areas (radius 1.5 m) by the north
#   wall, the "entrances", and two posts 2 m apart in front of each; the
#   sentries face the area's centre. Motion outside its area (the other
#   coalition walking to its posts) is not an intruder.
# - Two intruders i1 and i2: bodies without devices (so no method can take
#   them: they are not part of the nine-robot team) driven by the scenario's
#   script. i1 walks east into the west area from t = 12 s, i2 west into the
#   east area from t = 14 s, both at 0.3 m/s, and stop after 6 s.
# - Each task is judged against its intruder's real motion (target: the
#   intruder): detection_time is the time from when the intruder started
#   moving to the report, detection_error the distance of the reported
#   position from the intruder at that instant (at most 1 m to count).
# - Every robot has gps (a sensor only, not a resource of the task).
# Differs: no VFH or SLAM (gps, straight drives to the posts).
name: vig_adams_table2_reading3_run
arena: {width: 8, height: 8, walls: true}
seed: 3
duration: 18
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
  intruder:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices: []
robots:
  - {id: l1, type: laser_bot, pose: [1.0, 2.4, 1.5708]}
  - {id: l2, type: laser_bot, pose: [3.0, 2.4, 1.5708]}
  - {id: l3, type: laser_bot, pose: [5.0, 2.4, 1.5708]}
  - {id: l4, type: laser_bot, pose: [7.0, 2.4, 1.5708]}
  - {id: l5, type: laser_bot, pose: [1.5, 0.5, 1.5708]}
  - {id: c1, type: camera_bot, pose: [2.6, 0.5, 1.5708]}
  - {id: c2, type: camera_bot, pose: [3.6, 0.5, 1.5708]}
  - {id: c3, type: camera_bot, pose: [4.6, 0.5, 1.5708]}
  - {id: c4, type: camera_bot, pose: [5.6, 0.5, 1.5708]}
  - {id: i1, type: intruder, pose: [0.35, 6.6, 0]}
  - {id: i2, type: intruder, pose: [7.65, 6.6, 3.1416]}
controllers:
  default: {behavior: idle}
script:
  - {robot: i1, at: 12, left: 0.3, right: 0.3}
  - {robot: i1, at: 18, left: 0, right: 0}
  - {robot: i2, at: 14, left: 0.3, right: 0.3}
  - {robot: i2, at: 20, left: 0, right: 0}
tasks:
  - id: sentry1
    type: sentry
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
    place: [2.0, 6.0]
    radius: 1.5
    posts: [[1.0, 4.0], [3.0, 4.0]]
    target: i1
    deadline: 17
  - id: sentry2
    type: sentry
    arrives: 0.5
    value: 20
    max_size: 2
    needs: [{slot: post_a, kind: laser}, {slot: post_b, kind: laser}]
    constraints: [{different: [post_a, post_b]}]
    place: [6.0, 6.0]
    radius: 1.5
    posts: [[5.0, 4.0], [7.0, 4.0]]
    target: i2
    deadline: 17
allocation: {method: vig-adams, params: {k: 4, window: 0.05, cost_unused: 1, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5}}}
render: {width: 560, height: 560, snapshots_at: [11, 15], fov: false, sight_lines: false}
expect:
  # Table II reading 3: both tasks allocated to coalitions of two, formed live.
  - {task: sentry1, robots: [l1, l2]}
  - {task: sentry2, robots: [l3, l4]}
  # Carried out: each coalition reports its intruder within 3 s of its first
  # move, within 0.6 m of where it really was.
  - {task: sentry1, outcome: succeeded}
  - {task: sentry1, measured: {detection_time: {min: 0, max: 3}, detection_error: {max: 0.6}}}
  - {task: sentry2, outcome: succeeded}
  - {task: sentry2, measured: {detection_time: {min: 0, max: 3}, detection_error: {max: 0.6}}}
  # Posts held: the sentries stood still while watching.
  - {robot: l1, position: [1.0, 4.0], within: 0.15}
  - {robot: l4, position: [7.0, 4.0], within: 0.15}
