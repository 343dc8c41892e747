# A task number outside its declared range (box_push's push_speed must be
# > 0): the pushers would have stood still until the deadline.
world:
  arena: {width: 6, height: 4}
  objects: [{id: crate, shape: box, size: [0.8, 0.8], mass: 4, pose: [3, 2, 0]}]
resource_space: {bumper: {rarity: 1}}
robot_types:
  bot:
    body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}
    devices: [{kind: bumper}, {kind: gps, rate: 10}]
robots:
  - {id: a, type: bot, pose: [1, 1.5, 0]}
  - {id: b, type: bot, pose: [1, 2.5, 0]}
tasks:
  - id: push
    type: box_push
    value: 5
    target: crate
    needs: [{kind: bumper}, {kind: bumper}]
    numbers: {margin: 0.1, push_speed: -0.2}
allocation: {method: optimal}
