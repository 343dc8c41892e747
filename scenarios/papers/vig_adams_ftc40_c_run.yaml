# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006, section V-A,
# the fault-tolerance coefficient experiment with 40 robots, carried out in
# physics: Fig. 4(c), with the FTC and the increasing size function f(n).
# The allocation side of this figure is vig_adams_ftc40_c.yaml (same team,
# task and parameters, no world); here the live loop forms the coalition from
# the live team and the coalition pushes the box.
#
# As in the paper: 40 robots numbered 1 to 40 from right to left along the
# bottom of the arena, r1-r20 small (5 units of force), r21-r33 medium (15),
# r34-r40 large (25); every robot has a laser range finder and a radio; one
# box-pushing task requiring 55 units of force; k = 15, the 5% window, the
# FTC of eq. 20-21 (w1 = w2 = 0.5, lambda = 0.5). Expected coalition
# (the paper's and vig_adams_ftc40_c.yaml's): [r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11], BC 1.
#
# Reconstructed for physics (the paper gives no geometry):
# - A unit of force is a newton of traction: small robots drive with 5 N,
#   medium with 15 N, large with 25 N (bodies scaled with them).
# - "A very large box": 4.4 m x 0.8 m, 20 kg, floor friction 0.24, so
#   0.24 * 20 kg * 9.81 m/s^2 = 47.1 N holds it: the coalition's 55 N moves
#   it, the 11 small robots of Fig. 4(c) fit side by side along its face.
# - The box is pushed 1 m north (the distance of sections V-B and V-C; the
#   paper's FTC boxes "did not actually move": here they must). Rotation is
#   bounded by 10 degrees (the real-robot experiment's "acceptable limits").
#   A coalition with less than 47.1 N (nine small robots, or one large and
#   one medium) could not move it; two large robots (50 N) could, barely.
# - Every robot has gps (Player/Stage's localization) and a fiducial sensor
#   that reads the box's marker (Stage's laser beacons): sensors only, not
#   resources of the task.
# - Pushers take places along the face in coalition order, the first on the
#   east, so paths from the row (numbered east to west) do not cross. They
#   leave the packed row (0.37 m apart) straight ahead (0.7 m) and one after
#   another (1.5 s apart, the one nearest its way first: box_push's depart
#   and stagger), and aim 0.15 m past the metre (margin: their own progress
#   counts from the first bump, before the box yields).
# Differs: the paper ran Player/Stage with VFH navigation; here the pushers
# drive straight to their places (nothing lies between the row and the box).
name: vig_adams_ftc40_c_run
arena: {width: 15.4, height: 6, walls: true}
physics: {time_step: 0.0166667, velocity_iterations: 8, position_iterations: 3}
objects:
  - {id: big_box, kind: box, shape: box, size: [4.4, 0.8], pose: [7.7, 3.6, 0], mass: 20, friction: 0.24,
     color: [200, 140, 60], color_name: orange, fiducial: 101}
seed: 4
duration: 44
resource_space:
  laser: {rarity: 1}
  bumper: {rarity: 2, attributes: {force: {max: 25, combine: sum}}}
  comm: {rarity: 3}
robot_types:
  small:
    body: {shape: box, size: [0.3, 0.24], mass: 4, wheel_base: 0.2, max_wheel_speed: 0.7, max_force: 5}
    color: [120, 180, 240]
    devices: [{kind: bumper, force: 5}, {kind: laser, fov: 180, range: 4, beams: 16, rate: 10}, {kind: comm, range: 16}, {kind: gps, rate: 10}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  medium:
    body: {shape: box, size: [0.4, 0.3], mass: 7, wheel_base: 0.26, max_wheel_speed: 0.7, max_force: 15}
    color: [40, 120, 220]
    devices: [{kind: bumper, force: 15}, {kind: laser, fov: 180, range: 4, beams: 16, rate: 10}, {kind: comm, range: 16}, {kind: gps, rate: 10}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
  large:
    body: {shape: box, size: [0.5, 0.36], mass: 10, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 25}
    color: [20, 50, 150]
    devices: [{kind: bumper, force: 25}, {kind: laser, fov: 180, range: 4, beams: 16, rate: 10}, {kind: comm, range: 16}, {kind: gps, rate: 10}, {kind: fiducial, fov: 180, range: 5, rate: 10}]
robots:
  - {id: r1, type: small, pose: [15.00, 0.5, 1.5708]}
  - {id: r2, type: small, pose: [14.63, 0.5, 1.5708]}
  - {id: r3, type: small, pose: [14.26, 0.5, 1.5708]}
  - {id: r4, type: small, pose: [13.89, 0.5, 1.5708]}
  - {id: r5, type: small, pose: [13.52, 0.5, 1.5708]}
  - {id: r6, type: small, pose: [13.15, 0.5, 1.5708]}
  - {id: r7, type: small, pose: [12.78, 0.5, 1.5708]}
  - {id: r8, type: small, pose: [12.41, 0.5, 1.5708]}
  - {id: r9, type: small, pose: [12.04, 0.5, 1.5708]}
  - {id: r10, type: small, pose: [11.67, 0.5, 1.5708]}
  - {id: r11, type: small, pose: [11.30, 0.5, 1.5708]}
  - {id: r12, type: small, pose: [10.93, 0.5, 1.5708]}
  - {id: r13, type: small, pose: [10.56, 0.5, 1.5708]}
  - {id: r14, type: small, pose: [10.19, 0.5, 1.5708]}
  - {id: r15, type: small, pose: [9.82, 0.5, 1.5708]}
  - {id: r16, type: small, pose: [9.45, 0.5, 1.5708]}
  - {id: r17, type: small, pose: [9.08, 0.5, 1.5708]}
  - {id: r18, type: small, pose: [8.71, 0.5, 1.5708]}
  - {id: r19, type: small, pose: [8.34, 0.5, 1.5708]}
  - {id: r20, type: small, pose: [7.97, 0.5, 1.5708]}
  - {id: r21, type: medium, pose: [7.60, 0.5, 1.5708]}
  - {id: r22, type: medium, pose: [7.23, 0.5, 1.5708]}
  - {id: r23, type: medium, pose: [6.86, 0.5, 1.5708]}
  - {id: r24, type: medium, pose: [6.49, 0.5, 1.5708]}
  - {id: r25, type: medium, pose: [6.12, 0.5, 1.5708]}
  - {id: r26, type: medium, pose: [5.75, 0.5, 1.5708]}
  - {id: r27, type: medium, pose: [5.38, 0.5, 1.5708]}
  - {id: r28, type: medium, pose: [5.01, 0.5, 1.5708]}
  - {id: r29, type: medium, pose: [4.64, 0.5, 1.5708]}
  - {id: r30, type: medium, pose: [4.27, 0.5, 1.5708]}
  - {id: r31, type: medium, pose: [3.90, 0.5, 1.5708]}
  - {id: r32, type: medium, pose: [3.53, 0.5, 1.5708]}
  - {id: r33, type: medium, pose: [3.16, 0.5, 1.5708]}
  - {id: r34, type: large, pose: [2.79, 0.5, 1.5708]}
  - {id: r35, type: large, pose: [2.42, 0.5, 1.5708]}
  - {id: r36, type: large, pose: [2.05, 0.5, 1.5708]}
  - {id: r37, type: large, pose: [1.68, 0.5, 1.5708]}
  - {id: r38, type: large, pose: [1.31, 0.5, 1.5708]}
  - {id: r39, type: large, pose: [0.94, 0.5, 1.5708]}
  - {id: r40, type: large, pose: [0.57, 0.5, 1.5708]}
controllers:
  default: {behavior: idle}
tasks:
  - id: push_box
    type: box_push
    arrives: 0.5
    value: 55
    requires: {bumper.force: 55}
    robot_requires: {laser: 1, comm: 1}
    target: big_box
    distance: 1.0
    direction: [0, 1]
    deadline: 43
    numbers: {depart: 0.7, approach_speed: 0.6, stagger: 1.5, margin: 0.15}
# nearest_members: false: of interchangeable robots the paper lists the lowest
# indices (its coalition below); Coalesce's default sends the ones nearest the task.
allocation: {method: vig-adams, params: {k: 15, window: 0.05, cost_unused: 1, class_reduction: true, nearest_members: false, ftc: {enabled: true, w_balance: 0.5, lambda: 0.5, size_function: increasing}}}
render: {width: 924, height: 360, snapshots_at: [15, 38], fov: false, sight_lines: false}
expect:
  # Fig. 4(c): the coalition the paper reports, formed by the live loop.
  - {task: push_box, robots: [r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11]}
  - {task: push_box, score: 55}
  # Carried out: the box moved the required metre, turning less than 10 degrees.
  - {task: push_box, outcome: succeeded}
  - {task: push_box, measured: {displacement: {min: 1.0}, rotation_deg: {max: 10}}}
  - {object: big_box, displacement: {min: 1.0}, rotation_deg: {max: 10}}
