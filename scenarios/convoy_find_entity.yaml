# One task, every method (issue 9): a follower convoy with a find-entity
# precondition, which no paper has as one file. A scout must first find the
# marker robot hidden behind the wall in the north-east (`find_marker`, a
# find_entity task: judged by the scout's fiducial seeing the marker's
# fiducial 9 at the end); only then is the convoy announced (`after:
# [find_marker]`, scenarios/README.md "Task order"): a leader with gps and
# two followers without gps, which localize through a teammate's fiducial
# fixes (navigate's followers, IQ-ASyMTRe's F_G(self) <= F_G(X) + F_R(self, X)),
# drive in line to the depot in the east.
#
# Tasks are declared by type and numbers only; each method reads its own view
# of the roles (allocation/task_views.h). The team: one scout (fiducial,
# laser, gps), two leaders (gps, odometry, fiducial), two followers
# (odometry, fiducial, no gps), the marker (no devices). The file runs under
# every registered method (tests/CMakeLists.txt: scenario_methods.<name>.<method>);
# the expectations below hold for every method unless they name one.
name: convoy_find_entity
world:
  arena: {width: 14, height: 8}
  obstacles:
    - {id: wall, shape: box, size: [0.3, 3.5], pose: [9.0, 5.9, 0]}   # the wall that hides the marker
seed: 21
duration: 90
robot_types:
  scout:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: [0, 158, 115]
    devices:
      - {kind: fiducial, fov: 180, range: 4, rate: 10}
      - {kind: laser, fov: 180, range: 4, beams: 31, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
  leader:
    body: {shape: box, size: [0.45, 0.38]}
    color: [40, 90, 220]
    devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]
  follower:
    body: {shape: box, size: [0.45, 0.38]}
    color: [220, 50, 40]
    devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]
  marker:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices: []   # no method can take it
robots:
  - {id: scout, type: scout, pose: [1.0, 7.0, 0.0]}
  - {id: F2, type: follower, pose: [0.8, 2.0, 0.0]}
  - {id: F1, type: follower, pose: [2.0, 2.0, 0.0]}
  - {id: L1, type: leader, pose: [3.2, 2.0, 0.0]}
  - {id: L2, type: leader, pose: [3.2, 4.5, 0.0]}
  - {id: marker, type: marker, pose: [11.5, 6.8, 0.0], fiducial: 9}
controllers:
  default: {behavior: idle}
tasks:
  - {id: find_marker, type: find_entity, arrives: 0.5, value: 20, target: marker, deadline: 60,
     numbers: {target_fiducial: 9}}
  - {id: convoy, type: navigate, arrives: 0.5, value: 60, goal: [12.5, 2.0], deadline: 60,
     numbers: {followers: 2}, after: [find_marker]}
allocation: {method: vig-adams}   # the file's own; tests/CMakeLists.txt runs every method
render: {snapshot_every: 15}
expect:
  - {task: find_marker, outcome: succeeded}
  - {robot: marker, distance: {max: 0.05}}
  # Every method serves the convoy; two do not carry it out:
  # - hierarchical: Ren et al.'s matching degree (eq. 2) over the required
  #   dimensions puts every three-robot coalition beyond sigma2 = 1.5, since
  #   each member carries a fiducial where the roles need two (the follower
  #   slots): degree 2. The window fallback (allocation/README.md) takes the
  #   least over-supplied that can play the roles (BindRoles, inside Com).
  #   Until s14 that was {scout, F2, F1}: the scout leads from 4 m short of
  #   the goal, 7-8 m from the followers, who never saw it and lost their
  #   localizer after 10 s. The binding now asks each follower for a chain
  #   of sightings to a member with gps, so that coalition is refused; after
  #   the scout's find_marker it takes {F2, F1, L1} at t = 40.6 s, which
  #   arrives at t = 59.6 s.
  - {task: convoy, outcome: succeeded, method: vig-adams}
  # - leader-follower and exhaustive-15: Chen et al.'s utility ties {F1, L1,
  #   L2} and {F2, L1, L2}; equal utilities go to the coalition nearest the
  #   task's place (allocation/README.md), {F1, L1, L2}. The line puts L2,
  #   nearer the depot, behind the leader L1 and F1 last, but F1 starts 1.2 m
  #   behind L1: L2 cuts in, the three jam near x = 10.5 m and the convoy is
  #   still running at 90 s (seeds 1-6 alike; {F2, L1, L2}, where F2 starts
  #   2.4 m back, arrived on all six). A line-forming gap of the navigate
  #   behavior on an equal coalition, not a shortage of the coalition. No
  #   expectation states an outcome for them ("running" is none).
  - {task: convoy, outcome: succeeded, method: iq-asymtre}
  - {task: convoy, outcome: succeeded, method: optimal}
  - {task: convoy, outcome: succeeded, method: optimal-ilp}
  - {task: convoy, outcome: succeeded, method: hierarchical}
