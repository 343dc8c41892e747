# A time step this small made a run of zero steps, silently.
physics: {time_step: 1e-300}
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
