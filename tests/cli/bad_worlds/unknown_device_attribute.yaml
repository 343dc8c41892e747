# An attribute the camera does not have (accepted and ignored before the table).
robot_types:
  pusher:
    devices:
      - {kind: camera, fov: 60, zoom: 2}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
