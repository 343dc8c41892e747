# The live loop end to end: a box-pushing task arrives at t = 1 s, vig-adams
# forms a two-pusher coalition from the live team (the locational constraint
# puts the two bumpers on different robots), the box_push behavior takes the
# pushers to the crate's west face, synchronizes them and pushes; the outcome
# is judged from the crate's measured displacement. One pusher alone cannot
# move the crate (36.8 N of friction against 25 N of traction).
name: box_push_live
world: worlds/arena_10x10.yaml
seed: 3
duration: 40
resource_space:
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
  camera: {rarity: 2, attributes: {fov: {max: 180, combine: max}, range: {max: 10, combine: max}}}
robot_types:
  pusher:   # the arena's pusher with localization and comm added
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [40, 120, 220]
    devices:
      - {kind: bumper, push: 12}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}
      - {kind: gps, rate: 10}
      - {kind: comm, range: 10}   # the pushers synchronize by message (within comm range)
robots:
  - {id: p1, type: pusher, pose: [3.2, 4.4, 0.0]}
  - {id: p2, type: pusher, pose: [3.2, 5.6, 0.0]}
  - {id: p3, type: pusher, pose: [8.0, 1.5, 1.57]}
  - {id: w1, type: watcher, pose: [1.0, 1.0, 0.5]}
controllers:
  default: {behavior: idle}
  w1: {behavior: wander, speed: 0.3}
tasks:
  - id: push_crate
    type: box_push
    arrives: 1
    value: 100
    target: crate1
    distance: 1.0
    direction: [1, 0]
    deadline: 35
    needs:
      - {slot: push_a, kind: bumper, min: {push: 10}}
      - {slot: push_b, kind: bumper, min: {push: 10}}
    constraints: [{different: [push_a, push_b]}]
allocation: {method: vig-adams, params: {k: 2}}
render: {snapshot_every: 10}
expect:
  - {task: push_crate, outcome: succeeded}
  - {object: crate1, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  - {method: vig-adams, params: {k: 2}, task: push_crate, robots: [p1, p2]}
