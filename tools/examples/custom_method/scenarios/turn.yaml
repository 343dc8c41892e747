# The project's own task type `turn` (extensions.h): rover a turns in place
# for 2 s at 0.2 m/s per wheel; the type's judge measures its true heading
# change (turned_deg) and the run checks it. Run by CTest through
# `my_coalesce`, which registers the type.
name: turn
world: {arena: {width: 6, height: 6}}
seed: 5
duration: 4
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: gps, rate: 10}]
robots:
  - {id: a, type: rover, pose: [3.0, 3.0, 0.0]}
tasks:
  - {id: spin, type: turn, arrives: 0.5, value: 10, needs: [{kind: gps}], numbers: {seconds: 2}}
allocation: {method: optimal}
expect:
  - {task: spin, outcome: succeeded}
  - {task: spin, measured: {turned_deg: {min: 30}}}
