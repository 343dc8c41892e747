# Mid-task fault, foraging: the forager dies while it carries its puck. f1
# starts 1.3 m behind the red puck, facing it and the goal area beyond, so it
# sees the puck at once and pushes it toward (1.2, 5). At t = 9.5 s, when the
# puck is about half way (it starts moving at 5.1-5.9 s over seeds 1-3 and
# is pushed at 0.25 m/s), f1's drive dies with the puck against its bumper.
# The monitor notices the stalled drive and the method sends the spare f2,
# which finds the puck where f1 left it (in front of the dead robot) and
# pushes it on into the goal area.
#
# The puck stays against the dead f1's front; the point behind it, where f2
# would push from, is inside f1 (no robot can shove f1: 53 N of chassis
# friction against a drive's 25 N). f2 looks for it from in front of f1 and
# slides it east along f1's face with its bumper's corner, its side rubbing
# the face (west, 1.2 m to the wall, leaves no room to go round the puck),
# then goes round it and pushes it north.
#
# Open: 89 of 100 seeds pass (tools/bench/results/seeds_midtask_faults.txt,
# "After (s10)"; 80 after s9), the committed seed 5 among the passes. The
# fault is now found 2.3-3.0 s after it on every seed (the fault monitor's
# bound, stall_window + probe_time + a gps period: a puck at a dead bumper
# is no block, behaviors/fault_monitor.h); it was 2.5-8.3 s while the
# puck's contact read as blocked. The set-up is tight rather than unfair:
# the spare starts 5.5 m away at 0.35 m/s, and slide, loop round the puck
# and push take some 20 s of the 58 s deadline. The 11 failures: on 7 the
# puck is not slid off (seed 7 read: the spare's side runs 9-10 cm above
# the dead face, its gps fixes scatter 5-8 cm and its heading 0.1 rad, so
# the 0.14 rad tilt toward the face does not bring it down, and its
# bumper's corner passes over the puck); on 2 it is slid but left beside
# the face or pushed west; on 2 it is on its way at the deadline. Not run
# by CTest.
name: fault_carrying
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
  - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [1.2, 2.5], mass: 0.2, color_name: red}
robots:
  - {id: f1, type: forager, pose: [1.2, 1.2, 1.5708]}
  - {id: f2, type: forager, pose: [5.0, 1.0, 2.0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: gather
    type: forage
    arrives: 0.5
    value: 10
    goal: [1.2, 5.0]
    radius: 0.6
    count: 1
    color: red
    deadline: 58
    needs: [{kind: camera}]
allocation: {method: optimal}
faults:
  - {at: 9.5, robot: f1, stop: true}
render: {snapshot_every: 10}
expect:
  - {task: gather, outcome: succeeded}
  - {object: red1, position: [1.2, 5.0], within: 0.6}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
