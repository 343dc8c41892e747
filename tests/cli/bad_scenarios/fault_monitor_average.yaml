world: {arena: {width: 6, height: 6}}
robot_types: {bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: laser, fov: 180, range: 3, beams: 8}]}}
robots: [{id: a, type: bot, pose: [1, 1]}]
fault_monitor: {stall_window: 1.0, average: 0.8}
