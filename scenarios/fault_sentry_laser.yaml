# Mid-task fault, sentry duty: the laser of the only sentry that sees the
# intruder dies just after the intruder started to move. Both sentries face
# the arena's centre (4, 4) from their posts, s1 from (2, 2) at 45 degrees,
# s2 from (6, 2) at 135 degrees. The intruder x starts at t = 12 s from
# (7.4, 0.5), in s2's blind half (its laser sees 180 degrees, from 45 to 225)
# and 5.6 m from s1 (inside its 6 m range), and walks slowly (0.15 m/s) north
# until t = 24 s, staying in s2's blind half and in s1's field. At t = 12.05
# s, before s1 could compare two scans with x moving (scans every 0.1 s),
# s1's laser dies. The monitor notices the silence (five scan periods); the
# method forms {s2, s3}: s2 keeps its post, the spare s3 takes s1's, where s1
# still stands (its drive works, it is dropped, idle), so the post moves 0.6
# m from s1, across the watch direction on s3's side, turned 11 degrees toward
# the centre (as far as s3's straight drive there passes s1 0.5 m off: s3
# does not drive through s1, which s2 would take for an intruder); once s3
# stands watch it sees x still walking when x is within its 6 m range.
#
# 99 of 100 seeds pass (tools/bench/results/seeds_midtask_faults.txt, "After
# (s8)"; 72 with the post straight across, which put x 5.8-6.1 m away, at the
# edge of the laser's range). The margin is thin: the turned post is only
# about 0.1 m nearer x, still near the edge of the 6 m range.
# The sentries carry comm devices: without teammates' poses a sentry still
# walking to its post is an intruder to the one already watching.
name: fault_sentry_laser
world: {arena: {width: 8, height: 8}}
seed: 11
duration: 30
resource_space:
  laser: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  sentry:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices:
      - {kind: laser, fov: 180, range: 6, beams: 61, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
      - {kind: comm, range: 10}   # teammates' poses: a sentry still walking to its post is no intruder
  walker:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: red
    devices:
      - {kind: bumper}
robots:
  - {id: s1, type: sentry, pose: [2.0, 4.5, -1.57]}
  - {id: s2, type: sentry, pose: [6.0, 4.5, -1.57]}
  - {id: s3, type: sentry, pose: [0.8, 1.0, 0.0]}
  - {id: x, type: walker, pose: [7.4, 0.5, 1.5708]}
controllers:
  default: {behavior: idle}
script:
  - {robot: x, at: 12, left: 0.15, right: 0.15}
  - {robot: x, at: 24, left: 0, right: 0}
tasks:
  - id: watch
    type: sentry
    arrives: 0.5
    value: 10
    target: x
    posts: [[2.0, 2.0], [6.0, 2.0]]
    deadline: 29
    needs: [{kind: laser, count: 2}]
allocation: {method: optimal}
faults:
  - {at: 12.05, robot: s1, device: laser, kill: true}
render: {snapshot_every: 5}
expect:
  - {task: watch, outcome: succeeded}
  - {robot: s3, position: [2.0, 2.0], within: 0.8}   # s1's post, moved 0.6 m clear of s1
  - {robot: s2, position: [6.0, 2.0], within: 0.3}
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
