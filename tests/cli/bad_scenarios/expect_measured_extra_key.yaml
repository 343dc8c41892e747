world: {arena: {width: 6, height: 6}}
resource_space: {laser: {rarity: 1}}
robot_types: {bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: laser, fov: 180, range: 3, beams: 8}, {kind: gps}]}}
robots: [{id: a, type: bot, pose: [1, 1]}, {id: b, type: bot, pose: [2, 1]}]
tasks:
  - {id: watch, type: sentry, value: 1, needs: [{kind: laser}], posts: [[3, 3]], target: b}
expect:
  - {task: watch, measured: {detection_time: {max: 3}}, outcome: succeeded}
