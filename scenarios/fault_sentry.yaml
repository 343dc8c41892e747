# Fault injection in the live loop, sentry duty: two sentries go to their
# posts to watch the arena for motion with their lasers. At t = 1.5 s, on
# the way, s1's laser dies (it produces no more scans). The coalition
# notices the silence after five scan periods; s1 is dropped (a sentry
# without a laser cannot watch), the task is announced again and the method
# forms {s2, s3} from the robots left: s2 keeps its post, the spare s3 takes
# s1's. At t = 12 s an intruder drives into the arena's middle and is still
# detected.
name: fault_sentry
world: {arena: {width: 8, height: 8}}
seed: 11
duration: 20
resource_space:
  laser: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  sentry:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices:
      - {kind: laser, fov: 180, range: 6, beams: 61, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
  walker:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices:
      - {kind: bumper}
robots:
  - {id: s1, type: sentry, pose: [2.0, 4.5, -1.57]}
  - {id: s2, type: sentry, pose: [6.0, 4.5, -1.57]}
  - {id: s3, type: sentry, pose: [0.8, 1.0, 0.0]}
  - {id: x, type: walker, pose: [4.0, 7.4, -1.57]}
controllers:
  default: {behavior: idle}
script:
  - {robot: x, at: 12, left: 0.3, right: 0.3}
  - {robot: x, at: 16, left: 0, right: 0}
tasks:
  - id: watch
    type: sentry
    arrives: 0.5
    value: 10
    posts: [[2.0, 2.0], [6.0, 2.0]]
    deadline: 19
    needs: [{kind: laser, count: 2}]
allocation: {method: optimal}
faults:
  - {at: 1.5, robot: s1, device: laser, kill: true}
render: {snapshot_every: 5}
expect:
  - {task: watch, outcome: succeeded}
  - {robot: s3, position: [2.0, 2.0], within: 0.3}
  - {robot: s2, position: [6.0, 2.0], within: 0.3}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
