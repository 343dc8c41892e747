# 1e39 is finite as a double and infinite as Box2D's float.
obstacles:
  - id: wedge
    shape: polygon
    vertices: [[0, 0], [1e39, 0], [0, 1]]
    pose: [4, 4, 0]
robot_types:
  pusher: {}
robots:
  - {id: r1, type: pusher, pose: [2, 2]}
