robot_types:
  pusher:
    devices:
      - {kind: camera, name: front}
      - {kind: laser, name: front}
