# A task parameter naming a robot the team lacks: accepted at load, the run
# then failed in its first allocation round (exit 3).
world: {arena: {width: 6, height: 4}}
resource_space: {gps: {rarity: 1}}
robot_types:
  bot:
    body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}
    devices: [{kind: gps, rate: 10}]
robots:
  - {id: a, type: bot, pose: [1, 1, 0]}
tasks:
  - {id: go, type: navigate, value: 5, needs: [{kind: gps}], goal: [4, 1], params: {robot: zz}}
allocation: {method: iq-asymtre}
