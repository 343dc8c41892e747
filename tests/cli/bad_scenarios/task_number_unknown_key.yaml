# A task number its type does not declare (navigate has no `spacng`): was
# accepted and ignored, so the line kept its default spacing unseen.
world: {arena: {width: 6, height: 4}}
resource_space: {gps: {rarity: 1}}
robot_types:
  bot:
    body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}
    devices: [{kind: gps, rate: 10}]
robots:
  - {id: a, type: bot, pose: [1, 1, 0]}
tasks:
  - {id: go, type: navigate, value: 5, needs: [{kind: gps}], goal: [4, 1], numbers: {spacng: 2}}
allocation: {method: optimal}
