robot_types:
  pusher:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheelbase: 0.33}
