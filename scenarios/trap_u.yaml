# Global planning past a U-shaped trap (issue 13): two gps rovers at the west
# end of worlds/trap_u.yaml each get a goal at the east end, straight behind
# the U. Driving at the goal leads into the U, where the local planner alone
# is caught (walls ahead and to both sides). The navigate behavior plans over
# the static map instead whenever a wall hides the goal and follows the plan
# with local avoidance, so each rover goes around an arm of the U.
#
# Tolerances: a rover arrives within half the goal radius (0.15 m) of its
# goal, its gps noise is ~5 cm, so 0.3 m is arrival with margin. The path
# around an arm is ~9 m against a straight line of 7 m; 14 m allows for the
# local planner's swerves around the other rover, while a rover that loops
# inside the U for the run (0.5 m/s x 40 s) goes far beyond it or never
# arrives. The deadline (35 s) is the path at 0.5 m/s with 15 s to spare.
name: trap_u
world: worlds/trap_u.yaml
seed: 3
duration: 40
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
  - {id: a, type: rover, pose: [1.0, 2.5, 0.0]}
  - {id: b, type: rover, pose: [1.0, 3.5, 0.0]}
tasks:
  - {id: go_a, type: navigate, arrives: 0.5, value: 10, goal: [8.0, 2.5], radius: 0.3, deadline: 35,
     needs: [{kind: gps}]}
  - {id: go_b, type: navigate, arrives: 0.5, value: 10, goal: [8.0, 3.5], radius: 0.3, deadline: 35,
     needs: [{kind: gps}]}
allocation: {method: optimal}
render: {snapshot_every: 10, trails: 40}
expect:
  - {task: go_a, outcome: succeeded}
  - {task: go_b, outcome: succeeded}
  - {robot: a, distance: {max: 14}}
  - {robot: b, distance: {max: 14}}
