# Numbers on a task without a type: nothing reads them, so none is allowed.
world: {arena: {width: 6, height: 4}}
resource_space: {gps: {rarity: 1}}
robot_types:
  bot:
    body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}
    devices: [{kind: gps, rate: 10}]
robots:
  - {id: a, type: bot, pose: [1, 1, 0]}
tasks:
  - {id: go, value: 5, needs: [{kind: gps}], numbers: {speed: 1}}
allocation: {method: optimal}
