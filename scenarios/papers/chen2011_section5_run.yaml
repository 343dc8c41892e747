# Chen, Yan, Chen, Sun, "Resource Constrained Multirobot Task Allocation with a
# Leader-Follower Coalition Method", section V, carried out in physics: the 10
# robots of Table II form the leader-follower coalitions of the paper for t1,
# t2 and t3 (Table I) in one live allocation round, then carry the tasks out.
# The allocation side, with every reconstruction of the robots and the
# paper's inconsistencies, is chen2011_section5.yaml; this file keeps its
# resource devices, weights, minima and relative positions unchanged.
#
# The paper's tasks are abstract resource bundles. Mapped to executable task
# types (and why):
#  - t1 "area search and object manipulation" (key resource: arm; coalition
#    {r8; r1, r7}) -> box_push of crate_t1: the two arm robots r8 and r1
#    manipulate the crate, which one of them cannot move (0.25 * 15 kg * 9.81 =
#    36.8 N of ground friction against 25 N of traction, 50 N for two); r7,
#    whose camera t1 needs, is the watcher that tracks the crate's progress
#    (the pusher-watcher pattern of box_push). There is no lifting in the
#    plane, so the arm's lift becomes a push.
#  - t2 "area exploration" (key resource: camera; {r5; r9}) -> navigate: the
#    two camera robots explore the arena's east end, each driving to its own
#    survey post (posts), judged by their final distance to the posts.
#  - t3 "cargo transportation" (key resource: bumper; {r2; r3, r4, r6}) ->
#    box_push of cargo_t3, a load that needs three pushers (0.3 * 20 kg * 9.81
#    = 58.9 N against 50 N for two, 75 N for three; measured with scripted
#    pushers at 0.3 m/s for 8 s: two move it 1.6 cm, three 2.06 m): r2 and r6 (the bumpers)
#    and r3 (a container) push, r4 (the camera) watches.
#
# What the world adds that the allocation does not see (the resource devices
# are exactly chen2011_section5.yaml's, so the allocation is the paper's):
#  - every robot carries gps (pose source for the behaviors) and the pushers
#    a laser fiducial sensor (to find the box and its face); neither is in the
#    resource space, so they are sensors only;
#  - r1, r8 and r3 carry a touch bumper with push 0 (a contact switch on the
#    front, how box_push recognises a pusher); bumper is a resource kind, but
#    a bumper rated 0 is useless by eq. 8 for t3's minimum of 12 kg, so no
#    coalition, leader or utility changes (the allocation criteria below are
#    the paper's and pass);
#  - all bodies are the default 0.45 m x 0.38 m robot (25 N, 0.7 m/s): the
#    paper gives no bodies, and the bumper's rated push (kg) is not turned
#    into traction, so every pusher pushes with 25 N.
# Positions: chen2011_section5.yaml's shifted by (+3.5, +4.5) m into a 13 m x
# 9 m arena (the leader-follower coalitions depend only on distances).
# Differs from the paper: the paper simulates execution only abstractly
# (it reports the allocation); the crates, posts and directions are ours.
name: chen2011_section5_run
world:
  arena: {width: 13, height: 9, walls: true}
  physics: {time_step: 0.0166667}
  objects:
    - {id: crate_t1, kind: box, shape: box, size: [1.0, 1.0], pose: [7.25, 6.5, 0], mass: 15, friction: 0.25,
       color: [200, 140, 60], color_name: orange, fiducial: 101}
    - {id: cargo_t3, kind: box, shape: box, size: [1.0, 1.6], pose: [4.5, 1.6, 0], mass: 20, friction: 0.3,
       color: [230, 200, 40], color_name: yellow, fiducial: 102}
seed: 5
duration: 32
resource_space:
  arm:       {rarity: 1, attributes: {lift: {max: 8, combine: sum}}}
  bumper:    {rarity: 2, attributes: {push: {max: 20, combine: sum}}}
  container: {rarity: 3, attributes: {carry: {max: 60, combine: sum}}}
  camera:    {rarity: 4, attributes: {fov: {max: 180, combine: max}, range: {max: 6, combine: max}, rate: {max: 10, combine: max}}}
robot_types:
  # Table II's devices (chen2011_section5.yaml), plus gps and touch bumpers (above).
  r1:  {color: [120, 120, 120], devices: [{kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: arm, lift: 3}, {kind: container, carry: 30}, {kind: bumper, push: 0}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r2:  {color: [120, 120, 120], devices: [{kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper, push: 20}, {kind: camera, fov: 45, range: 1.5, rate: 10}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r3:  {color: [120, 120, 120], devices: [{kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: container, carry: 60}, {kind: bumper, push: 0}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r4:  {color: [120, 120, 120], devices: [{kind: camera, fov: 135, range: 6, rate: 3.3}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r5:  {color: [120, 120, 120], devices: [{kind: container, carry: 20}, {kind: camera, fov: 72, range: 2.4, rate: 5}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r6:  {color: [120, 120, 120], devices: [{kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper, push: 12}, {kind: container, carry: 60}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r7:  {color: [120, 120, 120], devices: [{kind: camera, fov: 108, range: 3.6, rate: 7}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r8:  {color: [120, 120, 120], devices: [{kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: arm, lift: 5}, {kind: camera, fov: 90, range: 3, rate: 3.3}, {kind: bumper, push: 0}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r9:  {color: [120, 120, 120], devices: [{kind: bumper, push: 6}, {kind: camera, fov: 81, range: 2.4, rate: 4}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r10: {color: [120, 120, 120], devices: [{kind: arm, lift: 8}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
robots:
  - {id: r1,  type: r1,  pose: [6.0, 5.7, 0.0]}
  - {id: r2,  type: r2,  pose: [1.5, 4.8, 0.0]}
  - {id: r3,  type: r3,  pose: [2.0, 3.5, 0.0]}
  - {id: r4,  type: r4,  pose: [2.0, 6.0, 0.0]}
  - {id: r5,  type: r5,  pose: [7.25, 3.0, 0.0]}
  - {id: r6,  type: r6,  pose: [3.5, 4.5, 0.0]}
  - {id: r7,  type: r7,  pose: [10.5, 5.0, 0.0]}
  - {id: r8,  type: r8,  pose: [8.5, 4.5, 0.0]}
  - {id: r9,  type: r9,  pose: [7.25, 2.0, 0.0]}
  - {id: r10, type: r10, pose: [6.0, 4.5, 0.0]}
controllers:
  default: {behavior: idle}
tasks:
  # Table I as in chen2011_section5.yaml; all three arrive at t = 1 s and the
  # round assigns them sequentially by priority, t1, t2, t3.
  - id: t1
    type: box_push
    arrives: 1
    priority: 3
    value: 1
    target: crate_t1
    distance: 1.0
    direction: [0, -1]
    numbers: {watch_distance: 1.8}
    deadline: 31
    needs:
      - {kind: arm, count: 1, min: {lift: 5}, weight: 1.0}
      - {kind: container, count: 1, min: {carry: 30}, weight: 0.9}
      - {kind: camera, count: 2, min: {fov: 72, range: 2.4, rate: 3.3}, weight: 0.8}
  - id: t2
    type: navigate
    arrives: 1
    priority: 2
    value: 1
    goal: [11.5, 2.0]
    posts: [[11.5, 2.8], [11.5, 1.2]]    # r5, r9
    radius: 0.3
    deadline: 31
    needs:
      - {kind: camera, count: 2, min: {fov: 72, range: 2.4, rate: 3.3}, weight: 1.0}
  - id: t3
    type: box_push
    arrives: 1
    priority: 1
    value: 1
    target: cargo_t3
    distance: 1.0
    direction: [1, 0]
    deadline: 31
    needs:
      - {kind: bumper, count: 1, min: {push: 12}, weight: 1.0}
      - {kind: container, count: 2, min: {carry: 20}, weight: 0.9}
      - {kind: camera, count: 2, min: {fov: 36, range: 1.2, rate: 3.3}, weight: 0.8}
allocation: {method: leader-follower, params: {monitoring_distance: 3}}
render: {snapshot_every: 8}
expect:
  # Measured in the world.
  - {task: t1, outcome: succeeded}
  - {object: crate_t1, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  - {task: t2, outcome: succeeded}
  - {robot: r5, position: [11.5, 2.8], within: 0.3}
  - {robot: r9, position: [11.5, 1.2], within: 0.3}
  - {task: t3, outcome: succeeded}
  - {object: cargo_t3, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  # The paper's allocation (section V): `coalesce run` checks it on the live
  # round's coalitions, `coalesce allocate` on the start poses (nothing moves
  # before the round at t = 1 s).
  - {task: t1, robots: [r1, r7, r8]}
  - {task: t1, leader: r8}
  - {task: t1, score: {approx: 1.4785, tol: 0.001}}
  - {task: t2, robots: [r5, r9]}
  - {task: t2, leader: r5}
  - {task: t2, score: {approx: 0.6915, tol: 0.001}}
  - {task: t3, robots: [r2, r3, r4, r6]}
  - {task: t3, leader: r2}
  - {task: t3, score: {approx: 2.4406, tol: 0.001}}
