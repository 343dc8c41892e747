# Fault injection in the live loop, find-entity (Zhang and Parker's
# information task): one searcher sweeps the arena until its laser fiducial
# sensor sees the beacon robot, then faces it. At t = 1.5 s, during its
# first scan, f1's fiducial sensor dies (no more detections). The coalition
# notices the silence after five periods; f1 is dropped (it cannot see
# anything any more), the task is announced again, and the method sends the
# spare f2, which finds the beacon.
name: fault_find_entity
world: {arena: {width: 8, height: 8}}
seed: 13
duration: 40
resource_space:
  fiducial: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  searcher:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices:
      - {kind: fiducial, fov: 180, range: 4, rate: 10}
      - {kind: laser, fov: 180, range: 4, beams: 31, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
  beacon:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices:
      - {kind: bumper}
robots:
  - {id: f1, type: searcher, pose: [1.0, 1.0, 0.0]}
  - {id: f2, type: searcher, pose: [1.0, 7.0, 0.0]}
  - {id: beacon, type: beacon, pose: [6.8, 3.5, 0.0], fiducial: 9}
controllers:
  default: {behavior: idle}
tasks:
  - id: find
    type: find_entity
    arrives: 0.5
    value: 10
    target: beacon
    deadline: 38
    numbers: {target_fiducial: 9}
    needs: [{kind: fiducial}]
allocation: {method: optimal}
faults:
  - {at: 1.5, robot: f1, device: fiducial, kill: true}
render: {snapshot_every: 10}
expect:
  - {task: find, outcome: succeeded}
  - {robot: f1, distance: {max: 0.5}}
  - {robot: f2, position: [6.8, 3.5], within: 4.0}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
