# One task, every method (issue 9): a 30-robot mixed team with 8 tasks, which
# no paper has. Every task is declared by its type and numbers only; the roles
# of each type (behaviors/task_roles.cc) give every method its own view
# (allocation/task_views.h):
#  - push_tote: a 3 kg tote one pusher moves (14.7 N of friction against 25 N);
#  - push_crate_a, push_crate_b: 15 kg crates two pushers move (36.8 N against
#    2 x 25 N), the second announced at 8 s;
#  - gather_red: two foragers deliver the two red pucks to the south-east bay;
#  - gather_blue: one forager delivers the blue puck to the east bay;
#  - watch: two guards take the posts and watch with their lasers for the
#    walker, who starts at 14 s;
#  - convoy: a leader with gps and two followers without it drive in line to
#    the east (followers localize through a teammate's fiducial fixes);
#  - find_marker: a seeker finds the marker robot (fiducial 99) in the north.
# Thirty robots of seven types: 9 pushers (bumper, fiducial, odometry), 6
# scouts (camera, sonar, odometry), 3 guards (laser, odometry), 3 leaders
# (gps), 4 followers (fiducial, odometry), 3 seekers (fiducial, gps), a walker
# and the marker (no devices: no method takes them).
# Each type has spares. Spares stand by the idle controller; one that a task's
# robot is jammed against steps aside (behaviors/jam_monitor.h: the convoy's
# followers pass the spare followers this way). The file's own method is
# vig-adams; CTest runs it under every registered method
# (tests/CMakeLists.txt: scenario_methods.warehouse_30.<method>), `optimal`
# included since its branch and bound counts interchangeable robots by class
# (allocation/README.md; before, robot by robot, it reached its node limit
# here with every task unassigned). An expectation naming a `method` holds
# for that method only.
name: warehouse_30
world:
  arena: {width: 20, height: 14}
  objects:
    - {id: tote, kind: box, shape: box, size: [0.5, 0.5], pose: [4.5, 1.5, 0], mass: 3, friction: 0.5,
       color: [230, 180, 40], color_name: yellow, fiducial: 201}
    - {id: crate_a, kind: box, shape: box, size: [1.0, 1.0], pose: [4.5, 5.0, 0], mass: 15, friction: 0.25,
       color: [200, 140, 60], color_name: orange, fiducial: 202}
    - {id: crate_b, kind: box, shape: box, size: [1.0, 1.0], pose: [4.5, 9.0, 0], mass: 15, friction: 0.25,
       color: [200, 140, 60], color_name: orange, fiducial: 203}
    - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [13.5, 3.0], mass: 0.2, color_name: red}
    - {id: red2, kind: puck, shape: circle, radius: 0.05, pose: [15.5, 2.0], mass: 0.2, color_name: red}
    - {id: blue1, kind: puck, shape: circle, radius: 0.05, pose: [15.0, 5.2], mass: 0.2, color_name: blue}
seed: 30
duration: 90
robot_types:
  # Each type carries what its roles need and little more, so that the types
  # overlap only where a real team's would: a pusher (bumper, fiducial for the
  # box) can also follow in a convoy, a leader or a seeker (gps) can lead or
  # follow.
  pusher:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [40, 120, 220]
    devices:
      - {kind: bumper, push: 12}
      - {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}
      - {kind: odometry, rate: 10}
      - {kind: comm, range: 12}
  scout:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [0, 158, 115]
    devices:
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: odometry, rate: 10}
      - {kind: comm, range: 12}
  guard:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: purple
    devices:
      - {kind: laser, fov: 180, range: 6, beams: 61, rate: 10}
      - {kind: odometry, rate: 10}
      - {kind: comm, range: 12}
  leader:
    body: {shape: box, size: [0.45, 0.38]}
    color: [86, 180, 233]
    devices: [{kind: gps}, {kind: odometry}, {kind: comm, range: 30}]
  follower:
    body: {shape: box, size: [0.45, 0.38]}
    color: [230, 159, 0]
    devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]
  seeker:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: [204, 121, 167]
    devices:
      - {kind: fiducial, fov: 180, range: 4, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: comm, range: 12}
  inert:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices: []   # the walker and the marker: no method can take them
robots:
  - {id: p1, type: pusher, pose: [1.2, 1.5, 0.0]}
  - {id: p2, type: pusher, pose: [1.2, 4.4, 0.0]}
  - {id: p3, type: pusher, pose: [1.2, 5.6, 0.0]}
  - {id: p4, type: pusher, pose: [1.2, 8.4, 0.0]}
  - {id: p5, type: pusher, pose: [1.2, 9.6, 0.0]}
  - {id: p6, type: pusher, pose: [1.2, 3.0, 0.0]}
  - {id: p7, type: pusher, pose: [1.2, 7.0, 0.0]}
  - {id: p8, type: pusher, pose: [2.4, 7.0, 0.0]}
  - {id: p9, type: pusher, pose: [3.6, 7.0, 0.0]}
  - {id: s1, type: scout, pose: [10.5, 0.8, 1.57]}
  - {id: s2, type: scout, pose: [11.5, 0.8, 1.57]}
  - {id: s3, type: scout, pose: [12.5, 0.8, 1.57]}
  - {id: s4, type: scout, pose: [10.5, 4.2, 0.0]}
  - {id: s5, type: scout, pose: [10.5, 5.4, 0.0]}
  - {id: s6, type: scout, pose: [9.3, 4.2, 0.0]}
  - {id: g1, type: guard, pose: [12.0, 9.8, 1.57]}
  - {id: g2, type: guard, pose: [14.5, 9.8, 1.57]}
  - {id: g3, type: guard, pose: [16.5, 9.8, 1.57]}
  - {id: F2, type: follower, pose: [7.8, 7.4, 0.0]}
  - {id: F1, type: follower, pose: [9.0, 7.4, 0.0]}
  - {id: L1, type: leader, pose: [10.2, 7.4, 0.0]}
  - {id: F3, type: follower, pose: [7.8, 8.6, 0.0]}
  - {id: F4, type: follower, pose: [9.0, 8.6, 0.0]}
  - {id: L2, type: leader, pose: [10.2, 8.6, 0.0]}
  - {id: L3, type: leader, pose: [11.4, 8.6, 0.0]}
  - {id: k1, type: seeker, pose: [0.6, 13.3, 0.0]}
  - {id: k2, type: seeker, pose: [0.6, 12.2, 0.0]}
  - {id: k3, type: seeker, pose: [0.6, 11.1, 0.0]}
  - {id: walker, type: inert, pose: [14.2, 12.6, 3.14]}
  - {id: marker, type: inert, pose: [7.5, 12.8, 0.0], fiducial: 99}
controllers:
  default: {behavior: idle}
script:
  - {robot: walker, at: 14, left: 0.3, right: 0.3}
  - {robot: walker, at: 17, left: 0, right: 0}
tasks:
  - {id: push_tote, type: box_push, arrives: 1, value: 30, target: tote, distance: 1.0, direction: [1, 0],
     deadline: 40, numbers: {pushers: 1}}
  - {id: push_crate_a, type: box_push, arrives: 1, value: 100, target: crate_a, distance: 1.0, direction: [1, 0],
     deadline: 45, numbers: {pushers: 2}}
  - {id: push_crate_b, type: box_push, arrives: 8, value: 100, target: crate_b, distance: 1.0, direction: [1, 0],
     deadline: 45, numbers: {pushers: 2}}
  - {id: gather_red, type: forage, arrives: 0.5, value: 40, goal: [18.8, 1.0], radius: 0.8, count: 2, color: red,
     deadline: 80, numbers: {foragers: 2}}
  - {id: gather_blue, type: forage, arrives: 0.5, value: 20, goal: [18.8, 5.2], radius: 0.8, count: 1, color: blue,
     deadline: 80, numbers: {foragers: 1}}
  - {id: watch, type: sentry, arrives: 0.5, value: 10, posts: [[12.0, 11.3], [14.5, 11.3]], target: walker,
     deadline: 25, numbers: {heading: 1.57}}
  - {id: convoy, type: navigate, arrives: 3, value: 60, goal: [16.5, 7.4], deadline: 60, numbers: {followers: 2}}
  - {id: find_marker, type: find_entity, arrives: 0.5, value: 20, target: marker, deadline: 60,
     numbers: {target_fiducial: 99}}
allocation: {method: vig-adams}   # the file's own; tests/CMakeLists.txt runs the others
render: {snapshot_every: 15}
expect:
  # Every method: each of these served and carried out.
  - {task: push_tote, outcome: succeeded}
  - {task: push_crate_a, outcome: succeeded}
  - {task: watch, outcome: succeeded}
  - {task: find_marker, outcome: succeeded}
  - {object: tote, displacement: {min: 1.0}}
  - {object: crate_a, displacement: {min: 1.0}}
  # What the methods do differently (seed 30, 2026-12-21; tools/bench/results/methods.txt):
  # - vig-adams, iq-asymtre and optimal-ilp carry out all 8 tasks.
  # - hierarchical (s11: a task's default manager groups are its nearest
  #   qualified robots, allocation/README.md) serves the convoy at t = 3 s
  #   with F1, F4 and L3 (before, with fixed spatial groups, at t = 58 s with
  #   F1, L1 and F4 on this seed and seed 2, never on seeds 1 and 3). Leaving
  #   at once through the crowd it has 1-2 of 3 members at the goal by the
  #   time limit on this seed and seeds 1 and 2 (it succeeds on seed 3). Its
  #   red foragers, the scouts s2 and s3, deliver 2 of 2 pucks on this seed
  #   (1 of 2 on seeds 1-3: the forage search's gap in a crowded arena,
  #   issue 13).
  # - leader-follower and exhaustive-15 (Chen et al.'s utility, blind to
  #   distance beyond the monitoring distance) pick the seekers k2 and k3
  #   from the north-west corner to lead the convoy and pusher p4 to follow.
  #   Until s14 the convoy ran from t = 3 s: p4, never localized, drove into
  #   crate_b's pushers and both tasks failed. The role binding now asks a
  #   follower for a chain of sightings to a member with gps (after turning
  #   on the spot, allocation/README.md), which p4 has from t = 13 s, when k2
  #   and k3 have come within its fiducial's range; push_crate_b (p5 and p7)
  #   has started by then and succeeds, and the convoy still fails: p4 loses
  #   its localizer on the way ("lost localizer: p4's position uncertainty
  #   grew ... without a fix"). Equal utilities go
  #   to the coalition nearest the task's place (s11): push_tote p1,
  #   push_crate_a p3 and p9 (exhaustive-15: p8 and p9), and the scouts s1,
  #   s2 (red) and s3 (blue), who deliver 2 of 2 and 1 of 1 pucks.
  # - optimal is not run on this file (see the header).
  - {task: push_crate_b, outcome: succeeded, method: vig-adams}
  - {task: push_crate_b, outcome: succeeded, method: hierarchical}
  - {task: push_crate_b, outcome: succeeded, method: iq-asymtre}
  - {task: push_crate_b, outcome: succeeded, method: optimal-ilp}
  - {task: gather_red, outcome: succeeded, method: vig-adams}
  - {task: gather_red, outcome: succeeded, method: hierarchical}
  - {task: gather_red, outcome: succeeded, method: iq-asymtre}
  - {task: gather_red, outcome: succeeded, method: optimal-ilp}
  - {task: gather_blue, outcome: succeeded, method: vig-adams}
  - {task: gather_blue, outcome: succeeded, method: hierarchical}
  - {task: gather_blue, outcome: succeeded, method: iq-asymtre}
  - {task: gather_blue, outcome: succeeded, method: optimal-ilp}
  - {task: convoy, outcome: succeeded, method: vig-adams}
  - {task: convoy, outcome: succeeded, method: iq-asymtre}
  - {task: convoy, outcome: succeeded, method: optimal-ilp}
  - {task: convoy, outcome: failed, method: hierarchical}
  - {task: convoy, outcome: failed, method: leader-follower}
  - {task: convoy, outcome: failed, method: exhaustive-15}
  - {task: push_crate_b, outcome: succeeded, method: leader-follower}
  - {task: push_crate_b, outcome: succeeded, method: exhaustive-15}
