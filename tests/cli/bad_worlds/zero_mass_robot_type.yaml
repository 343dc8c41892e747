robot_types:
  pusher:
    body: {shape: box, size: [0.45, 0.38], mass: 0}
