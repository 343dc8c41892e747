robot_types:
  pusher:
    devices:
      - {kind: bumper, push: 12}
      - {kind: xyz, range: 3}
