# box_push_live's crate push allocated by leader-follower (Chen et al.): the
# coalition names a leader (p1) and no push slots, so the behavior must place
# its pushers by geometry (p1 starts south and takes the south slot). With
# slots in role-name order the unnamed p2 took the south slot, p1 the north
# one, and they jammed head-on behind the crate on every seed. The criteria
# are box_push_live's, unchanged: the task's 1 m and its 10-degree rotation.
name: box_push_leader_follower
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
      - {kind: bumper, count: 2, min: {push: 10}, weight: 1.0}
allocation: {method: leader-follower, params: {monitoring_distance: 3}}
render: {snapshot_every: 10}
expect:
  - {task: push_crate, outcome: succeeded}
  - {object: crate1, displacement: {min: 1.0}, rotation_deg: {max: 10}}
