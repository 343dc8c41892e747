robot_types:
  pusher:
    devices:
      - {kind: camera, fov: wide, range: 6}
