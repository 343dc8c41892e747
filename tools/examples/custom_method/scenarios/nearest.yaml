# Two gps rovers and one navigate task to (3, 3): the nearest rover (a, at
# (1, 3)) goes. Run by `custom_method` with its own method, and by CTest
# through `coalesce run` with the file's method (optimal).
name: nearest
world: {arena: {width: 8, height: 6}}
seed: 5
duration: 8
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: laser, fov: 180, range: 4, beams: 31, rate: 10}, {kind: gps, rate: 10}, {kind: bumper}]
robots:
  - {id: a, type: rover, pose: [1.0, 3.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 0.8, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.5, value: 10, goal: [3.0, 3.0], radius: 0.3, needs: [{kind: gps}]}
allocation: {method: optimal}
expect:
  - {task: go, outcome: succeeded}
  - {robot: a, position: [3.0, 3.0], within: 0.35}
