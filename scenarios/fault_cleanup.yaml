# Fault injection in the live loop with no spare, cleanup: the one robot
# with a camera sets out to push the red puck to the nearest wall. At t = 1 s
# its camera dies (no more images). The coalition notices the silence after
# five frame periods; c1 is dropped (a cleaner that cannot see pucks cannot
# clean), the task is announced again, but the only other robot has no
# camera: no coalition can be formed, and the task fails with that reason,
# measured. The puck stays where it was.
name: fault_cleanup
world: {arena: {width: 6, height: 6}}
seed: 7
duration: 6
resource_space:
  camera: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  cleaner:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    devices:
      - {kind: bumper}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: gps, rate: 10}
  scout:   # no camera: it cannot take the task over
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices:
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: gps, rate: 10}
objects:
  - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [3.0, 3.0], mass: 0.2, color_name: red}
robots:
  - {id: c1, type: cleaner, pose: [1.5, 1.5, 0.8]}
  - {id: s1, type: scout, pose: [4.5, 4.5, 0.0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: clean
    type: cleanup
    arrives: 0.5
    value: 10
    count: 1
    color: red
    deadline: 30
    needs: [{kind: camera}]
allocation: {method: optimal}
faults:
  - {at: 1, robot: c1, device: camera, kill: true}
expect:
  - {task: clean, outcome: failed, reason: "no coalition could be formed without c1 camera silent"}
  - {object: red1, displacement: {max: 0.05}}
  - {faults: {faults_injected: {min: 1}, faults_detected: {min: 1}, failed: {min: 1}, completed_despite_faults: {max: 0}}}
