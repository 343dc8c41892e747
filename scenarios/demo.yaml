# The default scenario: two pushers move the heavy crate together (one alone
# cannot: 36.8 N of ground friction against 25 N of traction), a third pushes
# the light box, and two laser-carrying watchers and a pusher wander and
# avoid. Snapshots every 5 s and a video show robots moving, sensing (fields
# of view, fiducial sight lines) and pushing.
name: demo
world: worlds/arena_10x10.yaml
seed: 7
duration: 20
robots:
  - {id: r1, type: pusher, pose: [3.95, 4.78, 0.0]}
  - {id: r2, type: pusher, pose: [3.95, 5.22, 0.0]}
  - {id: r3, type: pusher, pose: [1.45, 6.0, 0.0]}
  - {id: r4, type: pusher, pose: [8.0, 1.2, 1.57]}
  - {id: w1, type: watcher, pose: [1.0, 1.0, 0.5]}
  - {id: w2, type: watcher, pose: [8.5, 5.5, 3.14]}
controllers:
  default: {behavior: wander, speed: 0.35}
script:
  - {robot: r1, at: 0.5, left: 0.3, right: 0.3}
  - {robot: r2, at: 0.5, left: 0.3, right: 0.3}
  - {robot: r1, at: 12, left: 0, right: 0}
  - {robot: r2, at: 12, left: 0, right: 0}
  - {robot: r3, at: 0, left: 0.25, right: 0.25}
  - {robot: r3, at: 9, left: 0, right: 0}
render: {width: 640, height: 480, snapshot_every: 5, video_fps: 30}
expect:
  - {object: crate1, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  - {object: box2, displacement: {min: 1.0}}
  - {robot: w1, distance: {min: 1.0}}
  - {robot: w2, distance: {min: 1.0}}
