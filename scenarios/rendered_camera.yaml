# Foraging on rendered cameras: the two foragers' cameras read their blobs
# from the pixels of the image MuJoCo's renderer draws from each camera's
# mount (`model: rendered`, worlds/README.md, Rendering), segmented by
# colour, instead of from the geometric camera model. They random-walk a
# 6 x 6 m arena for the red puck, tell it from the green one by its colour in
# the image, and push it into the goal area around (1, 5). The renderer poses
# its own model from the body states, so the run is the same on Box2D and
# MuJoCo worlds. `render.onboard` saves what f1's camera sees every 5 s
# (onboard/f1.camera/tSSSS.SS.png in the output folder).
name: rendered_camera
world: {arena: {width: 6, height: 6}}
seed: 5
duration: 60
resource_space:
  camera: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
robot_types:
  forager:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25, friction: 0.6}
    color: [0, 114, 178]  # blue: a grey robot would be floor-coloured to a rendered camera
    devices:
      - {kind: bumper}
      # 240 x 180 pixels: a 10 cm puck 6 m away is still 2.5 columns wide.
      - {kind: camera, model: rendered, fov: 60, range: 6, rate: 10, resolution_x: 240}
      - {kind: sonar, count: 8, range: 5, rate: 10}
      - {kind: gps, rate: 10}
objects:
  - {id: red1, kind: puck, shape: circle, radius: 0.05, pose: [2.5, 3.5], mass: 0.2, color_name: red}
  - {id: green1, kind: puck, shape: circle, radius: 0.05, pose: [5.2, 3.8], mass: 0.2, color_name: green}
robots:
  - {id: f1, type: forager, pose: [5.0, 1.0, 2.0]}
  - {id: f2, type: forager, pose: [3.0, 5.2, -1.0]}
controllers:
  default: {behavior: idle}
tasks:
  - id: gather
    type: forage
    arrives: 0.5
    value: 10
    goal: [1.0, 5.0]
    radius: 0.6
    count: 1
    color: red
    deadline: 58
    needs: [{kind: camera, count: 2}]
allocation: {method: optimal}
render: {snapshot_every: 10, onboard: {robots: [f1], every: 5}}
expect:
  - {task: gather, outcome: succeeded}
  - {object: red1, position: [1.0, 5.0], within: 0.6}
