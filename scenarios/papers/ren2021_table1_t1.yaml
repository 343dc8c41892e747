# Ren, Yu, Cao, Wu, Yu, Zhou, Tan (IEEE Systems Journal 2018), section IV-A:
# the 20 robots of Table I and the hunting task T1, allocated by the
# hierarchical coalition method (Algorithm 1, eq. 2, eq. 5).
#
# What the paper prints, and what this file reproduces (all three exactly):
#   "there are 60 effective robot coalitions"            -> stats.feasible 60
#   "no. 26 robot coalition, i.e., {R4,2,8, R4,2,9, R4,2,10}" -> robots [R8, R9, R10]
#                                                           (no. 26 in lexicographic Com order)
#   "a good matching degree of 1.496297"                 -> score 1.496297 (1.4962968...)
#
# Reconstruction and reading of the paper (each choice checked against the
# printed numbers; see allocation/hierarchical.cc):
# - Table I as extracted; R_{4,g,i} is written R<i> with group path
#   [M1, M2_<a>, M3_<g>]. "A four-layer framework": top manager M1 (layer 1),
#   two layer-2 managers (M2_1 over groups 1-2, M2_2 over groups 3-4; the
#   paper does not print them, but T2's "combination of the first and second
#   groups" needs groups 1 and 2, and not 3, under one manager), the four
#   group managers M3_g (layer 3) and the robots (layer 4).
# - s1..s7 are speed (m/s), camera_angle (deg), camera_pixels (s3, the
#   resolution as width x height pixels: 1280x1024 = 1310720), laser_angle
#   (deg), laser_range (m), payload (s6, kg, "a sum one") and arm_length (s7,
#   cm); all but s6 are "maximum type". Eq. 2 is invariant to the unit of s3,
#   not to how a resolution becomes one number; the pixel count gives 1.496297.
# - F(T1) = [0.5 40 1280x1024 270 10] = F~_T1: "only the first five resources
#   are necessary", so payload and arm_length are 0 (no need) and eq. 2 runs
#   over s1-s5 only. Over all seven the printed degree is not reached.
# - f_k^max and f_k^min of eq. 2 are over all 20 robots (f_2^min = 30 comes
#   from R18 and f_5^min = 6 from R7, both screened out for T1).
# - Screening drops R1 (1024x768), R7 (6 m laser), R14 (0.4 m/s) and R18
#   (30 deg camera): each group keeps 4 robots, each of which alone meets T1
#   (all five are max-type), so every group gives 2^4 - 1 = 15 coalitions: 60.
# - Eq. 5 is the argmax of the degree within [sigma1, sigma2] = [0.5, 1.5]
#   (section IV): 1.496297 is the largest below 1.5 ({R6, R8, R9, R10} has
#   1.539849, outside).
name: ren2021_table1_t1
resources:
  speed:         {combine: max}   # s1, m/s
  camera_angle:  {combine: max}   # s2, deg
  camera_pixels: {combine: max}   # s3, pixels
  laser_angle:   {combine: max}   # s4, deg
  laser_range:   {combine: max}   # s5, m
  payload:       {combine: sum}   # s6, kg
  arm_length:    {combine: max}   # s7, cm
robots:
  - {id: R1, group: [M1, M2_1, M3_1], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 786432, laser_angle: 270, laser_range: 10, payload: 5, arm_length: 70}}   # R_{4,1,1} 1024x768
  - {id: R2, group: [M1, M2_1, M3_1], busy: false, resources: {speed: 0.7, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 3, arm_length: 80}}   # R_{4,1,2} 1280x1024
  - {id: R3, group: [M1, M2_1, M3_1], busy: false, resources: {speed: 0.5, camera_angle: 90, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 4, arm_length: 70}}   # R_{4,1,3} 1280x1024
  - {id: R4, group: [M1, M2_1, M3_1], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 3145728, laser_angle: 270, laser_range: 10, payload: 1, arm_length: 70}}   # R_{4,1,4} 2048x1536
  - {id: R5, group: [M1, M2_1, M3_1], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 20, payload: 2, arm_length: 90}}   # R_{4,1,5} 1280x1024
  - {id: R6, group: [M1, M2_1, M3_2], busy: false, resources: {speed: 0.7, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,2,6} 1280x1024
  - {id: R7, group: [M1, M2_1, M3_2], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 6, payload: 5, arm_length: 70}}   # R_{4,2,7} 1280x1024
  - {id: R8, group: [M1, M2_1, M3_2], busy: false, resources: {speed: 0.5, camera_angle: 90, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 2, arm_length: 80}}   # R_{4,2,8} 1280x1024
  - {id: R9, group: [M1, M2_1, M3_2], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 3145728, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,2,9} 2048x1536
  - {id: R10, group: [M1, M2_1, M3_2], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 20, payload: 5, arm_length: 90}}   # R_{4,2,10} 1280x1024
  - {id: R11, group: [M1, M2_2, M3_3], busy: false, resources: {speed: 0.6, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 4, arm_length: 70}}   # R_{4,3,11} 1280x1024
  - {id: R12, group: [M1, M2_2, M3_3], busy: false, resources: {speed: 0.5, camera_angle: 60, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 5, arm_length: 80}}   # R_{4,3,12} 1280x1024
  - {id: R13, group: [M1, M2_2, M3_3], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1920000, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,3,13} 1600x1200
  - {id: R14, group: [M1, M2_2, M3_3], busy: false, resources: {speed: 0.4, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 4, arm_length: 80}}   # R_{4,3,14} 1280x1024
  - {id: R15, group: [M1, M2_2, M3_3], busy: false, resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 12, payload: 5, arm_length: 90}}   # R_{4,3,15} 1280x1024
  - {id: R16, group: [M1, M2_2, M3_4], busy: false, resources: {speed: 0.6, camera_angle: 90, camera_pixels: 1920000, laser_angle: 360, laser_range: 12, payload: 5, arm_length: 90}}   # R_{4,4,16} 1600x1200
  - {id: R17, group: [M1, M2_2, M3_4], busy: false, resources: {speed: 0.6, camera_angle: 60, camera_pixels: 3145728, laser_angle: 360, laser_range: 12, payload: 4, arm_length: 60}}   # R_{4,4,17} 2048x1536
  - {id: R18, group: [M1, M2_2, M3_4], busy: false, resources: {speed: 0.5, camera_angle: 30, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,4,18} 1280x1024
  - {id: R19, group: [M1, M2_2, M3_4], busy: false, resources: {speed: 0.6, camera_angle: 60, camera_pixels: 1920000, laser_angle: 360, laser_range: 20, payload: 2, arm_length: 70}}   # R_{4,4,19} 1600x1200
  - {id: R20, group: [M1, M2_2, M3_4], busy: false, resources: {speed: 0.7, camera_angle: 60, camera_pixels: 1920000, laser_angle: 360, laser_range: 12, payload: 2, arm_length: 70}}   # R_{4,4,20} 1600x1200
tasks:
  - id: T1
    value: 1
    requires:       {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10}
    robot_requires: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10}
allocation: {method: hierarchical, params: {sigma1: 0.5, sigma2: 1.5}}
expect:
  - {task: T1, robots: [R8, R9, R10]}                     # section IV-A, Fig. 1: no. 26
  - {task: T1, score: {approx: 1.496297, tol: 0.0000005}} # section IV-A: 1.496297
  - {stats: {feasible: 60}}                               # section IV-A: 60 effective coalitions
  - {stats: {generated: 60}}                              # every combination of the 4 x 4 qualified robots
