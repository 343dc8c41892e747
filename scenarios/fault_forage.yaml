# Fault injection in the live loop, foraging: two foragers random-walk a
# 6 x 6 m arena looking for the red puck to push into the goal area around
# (1, 5). At t = 2 s f1's drive dies while it wanders. The coalition notices
# from f1's own gps that it was commanded to move and did not, nor when
# probed with a reverse motion; f1 is dropped, the task is announced again
# and the method forms {f2, f3} from the robots left. The red puck still
# ends in the goal area.
#
# A healthy robot that is probed backs off: on seed 8 f3, wedged on f2,
# backed off 0.146 m in the probe; judged against the whole probe's 0.3 m
# it was declared stalled and the task failed for want of two cameras. The
# probe is measured between the mean times of its averaged ends (0.2 m with
# the default fault_monitor keys: stall_window 2 s, average 0.5 s,
# probe_time 1.5 s, probe_speed 0.2 m/s), and 0.12 m (gps noise) clears it.
name: fault_forage
world: {arena: {width: 6, height: 6}}
seed: 5
duration: 60
resource_space:
  camera: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  forager:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    devices:
      - {kind: bumper}
      - {kind: camera, fov: 60, range: 6, rate: 10}
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: gps, rate: 10}
objects:
  - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [2.5, 3.5], mass: 0.2, color_name: red}
  - {id: green1, kind: puck, shape: circle, radius: 0.05, pose: [5.2, 3.8], mass: 0.2, color_name: green}
robots:
  - {id: f1, type: forager, pose: [1.0, 1.0, 0.8]}
  - {id: f2, type: forager, pose: [5.0, 1.0, 2.0]}
  - {id: f3, type: forager, pose: [3.0, 5.2, -1.0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: gather
    type: forage
    arrives: 0.5
    value: 10
    goal: [1.0, 5.0]
    radius: 0.6
    count: 1
    color: red
    deadline: 58
    needs: [{kind: camera, count: 2}]
allocation: {method: optimal}
faults:
  - {at: 2, robot: f1, stop: true}
render: {snapshot_every: 10}
expect:
  - {task: gather, outcome: succeeded}
  - {object: red1, position: [1.0, 5.0], within: 0.6}
  - {robot: f1, distance: {max: 1.5}}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
