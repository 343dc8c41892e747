# NOT YET A REGRESSION TEST (kept in scenarios/experiments/, which CTest does
# not run): it passes on about half of seeds 1..100
# (tools/bench/results/seeds_traps.txt); the yielding team backs off but
# often stays in the other team's way at the corridor's mouth.
#
# Two coalitions cross a 1.2 m corridor in opposite directions (issue 13):
# worlds/corridor.yaml has one corridor, 2 m long, through a wall across the
# arena. Team west (w1, w2: rovers with an arm) must go east, team east (e1,
# e2: rovers with a container) west; each task needs both robots of one team,
# so the coalitions are the teams. They reach the corridor together and meet
# head on in it, where two rovers cannot pass (worlds/corridor.yaml). The
# live loop's jam monitor sees the standstill at close range and applies the
# yield rule: the coalition of lower task priority (here equal: then the
# robot id, e1 > w1, so team east) backs out and waits clear of the
# corridor until the other team is through, then goes.
#
# Tolerances: arrival is judged by the navigate task (each member within
# its line slot's radius, 0.3 m, of gps noise ~5 cm). The deadline (55 s)
# is a crossing of ~8 m at 0.5 m/s (16 s) for the first team, plus its
# wait (the other team's crossing and the back-off, ~25 s), with 15 s to
# spare; duration 60 s leaves the judge its last step.
name: corridor_crossing
world: worlds/corridor.yaml
seed: 4
duration: 60
resource_space:
  gps: {rarity: 3, attributes: {}}
  arm: {rarity: 1, attributes: {}}
  container: {rarity: 2, attributes: {}}
robot_types:
  west_rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: [40, 120, 220]
    devices:
      - {kind: laser, fov: 180, range: 4, beams: 31, rate: 10}
      - {kind: odometry, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
      - {kind: arm}
  east_rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    color: [220, 120, 40]
    devices:
      - {kind: laser, fov: 180, range: 4, beams: 31, rate: 10}
      - {kind: odometry, rate: 10}
      - {kind: gps, rate: 10}
      - {kind: bumper}
      - {kind: container}
robots:
  - {id: w1, type: west_rover, pose: [1.5, 2.3, 0.0]}
  - {id: w2, type: west_rover, pose: [1.5, 3.7, 0.0]}
  - {id: e1, type: east_rover, pose: [8.5, 2.3, 3.14159]}
  - {id: e2, type: east_rover, pose: [8.5, 3.7, 3.14159]}
tasks:
  - {id: eastward, type: navigate, arrives: 0.5, value: 10, goal: [8.8, 1.5], radius: 0.3, deadline: 55,
     needs: [{slot: a, kind: arm}, {slot: b, kind: arm}]}
  - {id: westward, type: navigate, arrives: 0.5, value: 10, goal: [1.2, 4.5], radius: 0.3, deadline: 55,
     needs: [{slot: a, kind: container}, {slot: b, kind: container}]}
allocation: {method: optimal}
# Two rovers' local planners stop each other with their bodies up to ~0.45 m
# apart (0.15 m clearance each, plus the 0.45 m free path a sector needs,
# less the slowdown), so a standoff here is "close" up to 0.5 m, more than
# the default (0.3 m: contact or nearly).
jams: {proximity: 0.5}
render: {snapshot_every: 10, trails: 60}
expect:
  - {task: eastward, outcome: succeeded}
  - {task: westward, outcome: succeeded}
