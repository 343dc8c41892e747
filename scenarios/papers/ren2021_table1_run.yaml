# Ren, Yu, Cao, Wu, Yu, Zhou, Tan (IEEE Systems Journal 2018), section IV-A,
# carried out in physics: the 20 robots of Table I in their four groups under
# the four-layer manager hierarchy; the hunting task T1 arrives at t = 1 s and
# the hierarchical method (Algorithm 1, eq. 2, eq. 5) forms no. 26, {R8, R9,
# R10}; the transportation task T2 arrives at t = 3 s while T1's coalition is
# still moving, so the round sees R8-R10 busy and forms no. 5, {R11, R12,
# R15}, from the remaining robots, as in the paper. The reading of Table I and
# of the paper (group paths, units of s1-s7, screening, eq. 2 over s1-s5 for
# T1) is ren2021_table1_t1.yaml's and ren2021_table1_t2.yaml's, unchanged; the
# resource vectors below are theirs cell for cell.
#
# The paper's tasks are abstract resource vectors. Mapped to executable task
# types (and why):
#  - T1 "hunting" (speed, camera, laser) -> navigate: the three hunters
#    surround the quarry (a marked static post at (4.0, 5.0)) by driving to
#    three posts 1 m west, south and east of it; judged by each hunter's final
#    distance to its post.
#  - T2 "transportation" (payload 10 kg in sum, arm 70 cm) -> box_push of
#    load_t2, a load that needs the coalition's combined push: 0.3 * 20 kg *
#    9.81 = 58.9 N of ground friction against 25 N of traction per robot, so
#    two robots (50 N) cannot move it and three (75 N) can (measured with
#    scripted pushers at 0.3 m/s for 8 s: two 1.6 cm, three 2.06 m). The paper's summed
#    payload (a sum resource) becomes summed push. The load is pushed 1 m
#    south, away from group 3's row. The task declares the three pushers
#    (numbers.pushers, the box_push role count), which the paper's vectors
#    cannot say: payload 10 from two robots of 5 met them, and optimal,
#    optimal-ilp and iq-asymtre sent two pushers, who stalled (0.07 m). The
#    role binding now refuses two under every method; hierarchical's no. 5
#    has three anyway.
#
# What was reconstructed for the world (the paper gives no geometry or bodies):
#  - the robots' devices follow Table I where the simulator has a counterpart:
#    s1 (speed) is the body's max_wheel_speed, s2 the camera's field of view,
#    s4 and s5 the laser's field of view and range; s3 (pixels), s6 (payload)
#    and s7 (arm length) have none. Every robot also carries a bumper, a laser
#    fiducial sensor and gps (box_push's contact switch, box finder and pose
#    source). In the plain form the allocation reads the resource vectors
#    only, never the devices, so none of this changes an allocation;
#  - the layout: group 1 (R1-R5) along the north-west wall, group 2 (R6-R10)
#    south-west, group 3 (R11-R15) north-east, group 4 (R16-R20) south-east,
#    1 m apart, facing the arena's middle, in a 14 m x 10 m arena.
# Differs from the paper: the paper reports allocations only; the quarry, the
# load, the posts and the arrival times are ours. T2's degree is the extracted
# table's 1.448571 (paper 1.462313; see ren2021_table1_t2.yaml).
name: ren2021_table1_run
world:
  arena: {width: 14, height: 10, walls: true}
  physics: {time_step: 0.0166667}
  obstacles:
    - {id: quarry, shape: circle, radius: 0.25, pose: [4.0, 5.0], color: red}
  objects:
    - {id: load_t2, kind: box, shape: box, size: [1.6, 1.0], pose: [10.0, 6.6, 0], mass: 20, friction: 0.3,
       color: [200, 140, 60], color_name: orange, fiducial: 101}
seed: 11
duration: 26
resources:
  speed:         {combine: max}   # s1, m/s
  camera_angle:  {combine: max}   # s2, deg
  camera_pixels: {combine: max}   # s3, pixels
  laser_angle:   {combine: max}   # s4, deg
  laser_range:   {combine: max}   # s5, m
  payload:       {combine: sum}   # s6, kg
  arm_length:    {combine: max}   # s7, cm
robot_types:
  # One type per robot: s1 -> max_wheel_speed, s2 -> camera fov, s4/s5 -> laser fov/range.
  r1:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r2:  {body: {max_wheel_speed: 0.7}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r3:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 90, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r4:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r5:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 270, range: 20, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r6:  {body: {max_wheel_speed: 0.7}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r7:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 6, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r8:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 90, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r9:  {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r10: {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 20, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r11: {body: {max_wheel_speed: 0.6}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r12: {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 60, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r13: {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r14: {body: {max_wheel_speed: 0.4}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r15: {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 40, range: 6, rate: 10}, {kind: laser, fov: 360, range: 12, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r16: {body: {max_wheel_speed: 0.6}, devices: [{kind: camera, fov: 90, range: 6, rate: 10}, {kind: laser, fov: 360, range: 12, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r17: {body: {max_wheel_speed: 0.6}, devices: [{kind: camera, fov: 60, range: 6, rate: 10}, {kind: laser, fov: 360, range: 12, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r18: {body: {max_wheel_speed: 0.5}, devices: [{kind: camera, fov: 30, range: 6, rate: 10}, {kind: laser, fov: 270, range: 10, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r19: {body: {max_wheel_speed: 0.6}, devices: [{kind: camera, fov: 60, range: 6, rate: 10}, {kind: laser, fov: 360, range: 20, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
  r20: {body: {max_wheel_speed: 0.7}, devices: [{kind: camera, fov: 60, range: 6, rate: 10}, {kind: laser, fov: 360, range: 12, beams: 16, rate: 10}, {kind: fiducial, fov: 180, range: 4, rate: 10, mount: [0.2, 0, 0]}, {kind: bumper}, {kind: gps, rate: 10}, {kind: comm, range: 10}]}
robots:
  - {id: R1, type: r1, pose: [1.0, 8.8, -1.5708], group: [M1, M2_1, M3_1], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 786432, laser_angle: 270, laser_range: 10, payload: 5, arm_length: 70}}   # R_{4,1,1} 1024x768
  - {id: R2, type: r2, pose: [2.0, 8.8, -1.5708], group: [M1, M2_1, M3_1], resources: {speed: 0.7, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 3, arm_length: 80}}   # R_{4,1,2} 1280x1024
  - {id: R3, type: r3, pose: [3.0, 8.8, -1.5708], group: [M1, M2_1, M3_1], resources: {speed: 0.5, camera_angle: 90, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 4, arm_length: 70}}   # R_{4,1,3} 1280x1024
  - {id: R4, type: r4, pose: [4.0, 8.8, -1.5708], group: [M1, M2_1, M3_1], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 3145728, laser_angle: 270, laser_range: 10, payload: 1, arm_length: 70}}   # R_{4,1,4} 2048x1536
  - {id: R5, type: r5, pose: [5.0, 8.8, -1.5708], group: [M1, M2_1, M3_1], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 20, payload: 2, arm_length: 90}}   # R_{4,1,5} 1280x1024
  - {id: R6, type: r6, pose: [1.0, 1.2, 1.5708], group: [M1, M2_1, M3_2], resources: {speed: 0.7, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,2,6} 1280x1024
  - {id: R7, type: r7, pose: [2.0, 1.2, 1.5708], group: [M1, M2_1, M3_2], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 6, payload: 5, arm_length: 70}}   # R_{4,2,7} 1280x1024
  - {id: R8, type: r8, pose: [3.0, 1.2, 1.5708], group: [M1, M2_1, M3_2], resources: {speed: 0.5, camera_angle: 90, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 2, arm_length: 80}}   # R_{4,2,8} 1280x1024
  - {id: R9, type: r9, pose: [4.0, 1.2, 1.5708], group: [M1, M2_1, M3_2], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 3145728, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,2,9} 2048x1536
  - {id: R10, type: r10, pose: [5.0, 1.2, 1.5708], group: [M1, M2_1, M3_2], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 20, payload: 5, arm_length: 90}}   # R_{4,2,10} 1280x1024
  - {id: R11, type: r11, pose: [8.0, 8.8, -1.5708], group: [M1, M2_2, M3_3], resources: {speed: 0.6, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 4, arm_length: 70}}   # R_{4,3,11} 1280x1024
  - {id: R12, type: r12, pose: [9.0, 8.8, -1.5708], group: [M1, M2_2, M3_3], resources: {speed: 0.5, camera_angle: 60, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 5, arm_length: 80}}   # R_{4,3,12} 1280x1024
  - {id: R13, type: r13, pose: [10.0, 8.8, -1.5708], group: [M1, M2_2, M3_3], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1920000, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,3,13} 1600x1200
  - {id: R14, type: r14, pose: [11.0, 8.8, -1.5708], group: [M1, M2_2, M3_3], resources: {speed: 0.4, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 4, arm_length: 80}}   # R_{4,3,14} 1280x1024
  - {id: R15, type: r15, pose: [12.0, 8.8, -1.5708], group: [M1, M2_2, M3_3], resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 12, payload: 5, arm_length: 90}}   # R_{4,3,15} 1280x1024
  - {id: R16, type: r16, pose: [8.0, 1.2, 1.5708], group: [M1, M2_2, M3_4], resources: {speed: 0.6, camera_angle: 90, camera_pixels: 1920000, laser_angle: 360, laser_range: 12, payload: 5, arm_length: 90}}   # R_{4,4,16} 1600x1200
  - {id: R17, type: r17, pose: [9.0, 1.2, 1.5708], group: [M1, M2_2, M3_4], resources: {speed: 0.6, camera_angle: 60, camera_pixels: 3145728, laser_angle: 360, laser_range: 12, payload: 4, arm_length: 60}}   # R_{4,4,17} 2048x1536
  - {id: R18, type: r18, pose: [10.0, 1.2, 1.5708], group: [M1, M2_2, M3_4], resources: {speed: 0.5, camera_angle: 30, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,4,18} 1280x1024
  - {id: R19, type: r19, pose: [11.0, 1.2, 1.5708], group: [M1, M2_2, M3_4], resources: {speed: 0.6, camera_angle: 60, camera_pixels: 1920000, laser_angle: 360, laser_range: 20, payload: 2, arm_length: 70}}   # R_{4,4,19} 1600x1200
  - {id: R20, type: r20, pose: [12.0, 1.2, 1.5708], group: [M1, M2_2, M3_4], resources: {speed: 0.7, camera_angle: 60, camera_pixels: 1920000, laser_angle: 360, laser_range: 12, payload: 2, arm_length: 70}}   # R_{4,4,20} 1600x1200
controllers:
  default: {behavior: idle}
tasks:
  - id: T1                       # hunting: F(T1) = [0.5 40 1280x1024 270 10], s1-s5 only
    type: navigate
    arrives: 1
    value: 1
    goal: [4.0, 5.0]
    posts: [[3.0, 5.0], [4.0, 4.0], [5.0, 5.0]]   # R8, R9, R10 in coalition order
    radius: 0.3
    deadline: 25
    requires:       {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10}
    robot_requires: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10}
  - id: T2                       # transportation: F(T2) = [... 10 70], F~_T2 = [... 2 70]
    type: box_push
    arrives: 3
    value: 1
    target: load_t2
    distance: 1.0
    direction: [0, -1]
    numbers: {pushers: 3, box_length: 1.0, box_width: 1.6, margin: 0.1}   # three pushers (58.9 N, above); along and across the push (south); margin: gps noise in the pushers' own progress
    deadline: 25
    requires:       {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 10, arm_length: 70}
    robot_requires: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 2, arm_length: 70}
allocation: {method: hierarchical, params: {sigma1: 0.5, sigma2: 1.5}}
render: {snapshot_every: 5, fov: false, sight_lines: false}   # 20 robots' wedges and sight lines hide the tasks
expect:
  # Measured in the world.
  - {task: T1, outcome: succeeded}
  - {robot: R8, position: [3.0, 5.0], within: 0.3}
  - {robot: R9, position: [4.0, 4.0], within: 0.3}
  - {robot: R10, position: [5.0, 5.0], within: 0.3}
  - {task: T2, outcome: succeeded}
  - {object: load_t2, displacement: {min: 1.0}, rotation_deg: {max: 10}}
  # The paper's allocations (section IV-A): `coalesce run` checks them on the
  # live rounds (T1 at 1 s, T2 at 3 s with R8-R10 busy), `coalesce allocate` on
  # one round with both tasks at the start poses (T1 is assigned first).
  - {task: T1, robots: [R8, R9, R10]}
  - {task: T1, score: {approx: 1.496297, tol: 0.0000005}}
  - {task: T2, robots: [R11, R12, R15]}
  - {task: T2, score: {approx: 1.448571, tol: 0.0000005}}
