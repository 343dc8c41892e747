# A box push whose pushers cannot see the box: bumpers and gps, but no
# fiducial, camera or laser (box_push's pusher role, behaviors/task_roles.cc).
world: {arena: {width: 8, height: 6}, objects: [{id: crate, shape: box, size: [0.6, 0.6], mass: 3, pose: [4, 3]}]}
robot_types: {pusher: {body: {shape: box, size: [0.4, 0.3], mass: 8, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 20}, devices: [{kind: bumper, push: 12}, {kind: gps}]}}
robots: [{id: p1, type: pusher, pose: [2, 2.5]}, {id: p2, type: pusher, pose: [2, 3.5]}]
tasks:
  - {id: push, type: box_push, value: 10, target: crate}
