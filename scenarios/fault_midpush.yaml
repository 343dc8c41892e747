# Mid-task fault, box pushing, at the worst moment: vig-adams forms the
# two-pusher coalition {p1, p2} and they start pushing the 1 m crate (it
# starts moving at 9.2-9.9 s over seeds 1-5); at t = 11.5 s, 1.6-2.3 s into
# the push with the crate some 0.3 m on its way, p1's drive dies against the
# rear face. p2 alone cannot move the crate (36.8 N of friction against 25 N
# of traction) and stalls; the failed push is diagnosed by probing both
# drives, p1 is dropped and the method forms {p2, p3}. Nobody can shove the
# dead p1 off the face (53 N of chassis friction against two drives' 50 N),
# so the push is re-planned on the free half of the face: a column, p2 at the
# crate, the spare p3 on p2's back. The crate is judged on its displacement
# from where it stood when the task first started.
name: fault_midpush
world: worlds/arena_10x10.yaml
seed: 3
duration: 60
resource_space:
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
  camera: {rarity: 2, attributes: {fov: {max: 180, combine: max}, range: {max: 10, combine: max}}}
robot_types:
  pusher:   # the arena's pusher with localization added
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [40, 120, 220]
    devices:
      - {kind: bumper, push: 12}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}
      - {kind: gps, rate: 10}
      - {kind: comm, range: 10}   # the pushers synchronize by message
robots:
  - {id: p1, type: pusher, pose: [2.2, 4.4, 0.0]}
  - {id: p2, type: pusher, pose: [2.2, 5.6, 0.0]}
  - {id: p3, type: pusher, pose: [1.0, 7.2, -1.0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: push_crate
    type: box_push
    arrives: 1
    value: 100
    target: crate1
    distance: 1.0
    direction: [1, 0]
    deadline: 55
    needs:
      - {slot: push_a, kind: bumper, min: {push: 10}}
      - {slot: push_b, kind: bumper, min: {push: 10}}
    constraints: [{different: [push_a, push_b]}]
allocation: {method: vig-adams, params: {k: 2}}
faults:
  - {at: 11.5, robot: p1, stop: true}
render: {snapshot_every: 10}
expect:
  - {task: push_crate, outcome: succeeded}
  - {object: crate1, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  - {faults: {faults_injected: {min: 1}, faults_detected: {min: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
