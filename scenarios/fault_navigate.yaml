# Fault injection in the live loop, navigation: one gps robot is sent to
# (7, 3). At t = 3 s its drive dies half way (no wheel force from then on).
# The coalition notices from the robot's own odometry that it was commanded
# to move and did not, nor when probed with a reverse motion; the robot is
# dropped, the task is announced again and the method sends the spare robot,
# which arrives. The stopped robot stays where it died, an obstacle.
name: fault_navigate
world: {arena: {width: 8, height: 6}}
seed: 5
duration: 30
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices:
      - {kind: laser, fov: 180, range: 4, beams: 31, rate: 10}
      - {kind: odometry, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
robots:
  - {id: a, type: rover, pose: [1.0, 3.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 1.0, 0.0]}
tasks:
  - id: go
    type: navigate
    arrives: 0.5
    value: 10
    goal: [7.0, 3.0]
    radius: 0.3
    deadline: 28
    needs: [{kind: gps}]
allocation: {method: optimal}
faults:
  - {at: 3, robot: a, stop: true}
render: {snapshot_every: 10}
expect:
  - {task: go, outcome: succeeded}
  - {robot: a, distance: {min: 0.5, max: 2.5}}
  - {robot: b, position: [7.0, 3.0], within: 0.35}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
