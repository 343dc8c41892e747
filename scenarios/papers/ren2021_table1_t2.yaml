# Ren, Yu, Cao, Wu, Yu, Zhou, Tan (IEEE Systems Journal 2018), section IV-A:
# the transportation task T2, allocated while T1's coalition {R8, R9, R10}
# (R_{4,2,8..10}, see ren2021_table1_t1.yaml) is executing, so those three
# robots are busy. Same 20 robots, framework and reading of the paper as
# ren2021_table1_t1.yaml (the source of that reading).
#
# F(T2)   = [0.5 40 1280x1024 270 10 10 70]  (s6 payload 10 kg, s7 arm 70 cm)
# F~_T2   = [0.5 40 1280x1024 270 10  2 70]
# Screening keeps R2 R3 R5 | R6 | R11 R12 R13 R15 | R16 R19 R20 (payload
# sums 9 | 3 | 17 | 9). Algorithm 1, depth-first from M1:
#   M2_1 (groups 1+2, payload 12) meets F(T2) but neither M3_1 (9) nor M3_2 (3)
#   does and Omega_rc is still empty: lines 12-15 combine their robots
#   (the paper's stars): no. 1 {R2 R3 R5 R6} 1.419711, no. 2 {R2 R3 R6} 0.962334
#   M2_2: M3_3 (17) meets, M3_4 (9) is pruned (the paper's diamonds):
#   no. 3 {R11 R12 R13} 0.885471       no. 4 {R11 R12 R13 R15} 2.420963 (> sigma2)
#   no. 5 {R11 R12 R15} 1.448571  <- eq. 5 winner
#   no. 6 {R11 R13 R15} 0.865997       no. 7 {R12 R13 R15} 1.176248
#   no. 8 {R12 R15} 0.536212
#
# Against the paper:
# - Winner: "no. 5 robot coalition becomes the winner" -- reproduced (no. 5 is
#   {R11, R12, R15}, numbered as Fig. 1's no. 26, stars before diamonds).
# - Candidates: the paper says seven, we find eight. Seven of the eight lie in
#   [sigma1, sigma2] = [0.5, 1.5] (no. 4 at 2.42 does not); no single-cell
#   change of Table I gives seven with the winner still no. 5, so the
#   extracted table is kept and the count of Algorithm 1's Omega_rc (8) is
#   expected here.
# - Degree: the paper prints 1.462313, the formulas give 1.448571 from the
#   extracted table. The difference is in s7 alone: 1.462313 is reproduced to
#   all printed digits when the arm-length term of eq. 2 is
#   (90 - 70) * 2 / 120 = 1/3 instead of (90 - 70) * 2 / (90 + 60) = 4/15,
#   i.e. when f_7^max + f_7^min = 120 (an arm of 30 cm somewhere in Table I,
#   e.g. R17's 60 being 30; R17 is screened out either way). With that one
#   cell every other T2 figure stays as above (no. 5 still wins). We trust
#   the extracted table and the formulas; the variant is checked in
#   tests/allocation/hierarchical_test.cc (Ren2021Table1T2S7Variant).
name: ren2021_table1_t2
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
  - {id: R8, group: [M1, M2_1, M3_2], busy: true , resources: {speed: 0.5, camera_angle: 90, camera_pixels: 1310720, laser_angle: 360, laser_range: 10, payload: 2, arm_length: 80}}   # R_{4,2,8} 1280x1024
  - {id: R9, group: [M1, M2_1, M3_2], busy: true , resources: {speed: 0.5, camera_angle: 40, camera_pixels: 3145728, laser_angle: 360, laser_range: 10, payload: 3, arm_length: 70}}   # R_{4,2,9} 2048x1536
  - {id: R10, group: [M1, M2_1, M3_2], busy: true , resources: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 360, laser_range: 20, payload: 5, arm_length: 90}}   # R_{4,2,10} 1280x1024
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
  - id: T2
    value: 1
    requires:       {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 10, arm_length: 70}
    robot_requires: {speed: 0.5, camera_angle: 40, camera_pixels: 1310720, laser_angle: 270, laser_range: 10, payload: 2, arm_length: 70}
allocation: {method: hierarchical, params: {sigma1: 0.5, sigma2: 1.5}}
expect:
  - {task: T2, robots: [R11, R12, R15]}                   # section IV-A, Fig. 2: no. 5
  - {task: T2, score: {approx: 1.448571, tol: 0.0000005}} # paper 1.462313: s7 range, see above
  - {stats: {feasible: 8}}                                # paper: seven (7 of 8 within [0.5, 1.5])
  - {stats: {generated: 30}}                              # Com over M2_1's 4 and M3_3's 4 robots
