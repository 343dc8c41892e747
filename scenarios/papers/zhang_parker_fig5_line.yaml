# Zhang and Parker, section IV-A, Fig. 4-5: coalition quality for a line of
# 1 to 9 followers with one leader at the front.
#
# Reconstructed: nine rows side by side, row N holding N followers and one
# leader, 6 m apart in y so that no row sees another. In each row the robots
# stand 2 m apart on a line, all facing +x, the leader at the front (the
# right); F<N>_1 is the last follower, whose task is to navigate and so to
# localize. The paper keeps a fixed distance between adjacent robots and
# reports 0.75 for one fiducial sighting "using the sensor models in [16]";
# with our sensor model q = (1 - (d/range)^2)(1 - (bearing/(fov/2))^2) and the
# 4 m, 180 degree fiducial, 2 m straight ahead gives exactly 1 - (2/4)^2 = 0.75.
# The leader's localization has quality 1 and transferred information is not
# scaled down (the paper: "we do not scale down the quality of information
# transferred"), hence reliability: 1. Coalition quality with N followers is
# then 0.75^N (Fig. 5, red line): 0.75, 0.5625, 0.4219, 0.3164, 0.2373,
# 0.1780, 0.1335, 0.1001, 0.0751, and the only coalition is the grand
# coalition of the row (Fig. 4).
#
# Differs from the paper: in Fig. 4 each robot blocks the view of the robot
# behind it. Without a world, visibility here is geometric (no occlusion); the
# robot two ahead is at 4 m, the edge of range, where the quality is 0 and the
# sighting unusable, so the result is the same. tests/allocation/
# iq_asymtre_test.cc also checks a line with 5 m sensors and occlusion.
# Fig. 5's blue line (the time the last follower needs to discover the
# coalition) is a wall-clock measurement of the paper's distributed processes
# and is not reproduced. The 54-robot team is too large to count feasible
# coalitions of any size; max_states bounds that count (stats.extra
# counts_complete is 0) without limiting the search for executable ones.
name: zhang_parker_fig5_line
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  # row 1: 1 follower(s), leader at x = 2
  - {id: F1_1, type: follower, pose: [0.0, 0.0, 0.0]}
  - {id: L1, type: leader, pose: [2.0, 0.0, 0.0]}
  # row 2: 2 follower(s), leader at x = 4
  - {id: F2_2, type: follower, pose: [2.0, 6.0, 0.0]}
  - {id: F2_1, type: follower, pose: [0.0, 6.0, 0.0]}
  - {id: L2, type: leader, pose: [4.0, 6.0, 0.0]}
  # row 3: 3 follower(s), leader at x = 6
  - {id: F3_3, type: follower, pose: [4.0, 12.0, 0.0]}
  - {id: F3_2, type: follower, pose: [2.0, 12.0, 0.0]}
  - {id: F3_1, type: follower, pose: [0.0, 12.0, 0.0]}
  - {id: L3, type: leader, pose: [6.0, 12.0, 0.0]}
  # row 4: 4 follower(s), leader at x = 8
  - {id: F4_4, type: follower, pose: [6.0, 18.0, 0.0]}
  - {id: F4_3, type: follower, pose: [4.0, 18.0, 0.0]}
  - {id: F4_2, type: follower, pose: [2.0, 18.0, 0.0]}
  - {id: F4_1, type: follower, pose: [0.0, 18.0, 0.0]}
  - {id: L4, type: leader, pose: [8.0, 18.0, 0.0]}
  # row 5: 5 follower(s), leader at x = 10
  - {id: F5_5, type: follower, pose: [8.0, 24.0, 0.0]}
  - {id: F5_4, type: follower, pose: [6.0, 24.0, 0.0]}
  - {id: F5_3, type: follower, pose: [4.0, 24.0, 0.0]}
  - {id: F5_2, type: follower, pose: [2.0, 24.0, 0.0]}
  - {id: F5_1, type: follower, pose: [0.0, 24.0, 0.0]}
  - {id: L5, type: leader, pose: [10.0, 24.0, 0.0]}
  # row 6: 6 follower(s), leader at x = 12
  - {id: F6_6, type: follower, pose: [10.0, 30.0, 0.0]}
  - {id: F6_5, type: follower, pose: [8.0, 30.0, 0.0]}
  - {id: F6_4, type: follower, pose: [6.0, 30.0, 0.0]}
  - {id: F6_3, type: follower, pose: [4.0, 30.0, 0.0]}
  - {id: F6_2, type: follower, pose: [2.0, 30.0, 0.0]}
  - {id: F6_1, type: follower, pose: [0.0, 30.0, 0.0]}
  - {id: L6, type: leader, pose: [12.0, 30.0, 0.0]}
  # row 7: 7 follower(s), leader at x = 14
  - {id: F7_7, type: follower, pose: [12.0, 36.0, 0.0]}
  - {id: F7_6, type: follower, pose: [10.0, 36.0, 0.0]}
  - {id: F7_5, type: follower, pose: [8.0, 36.0, 0.0]}
  - {id: F7_4, type: follower, pose: [6.0, 36.0, 0.0]}
  - {id: F7_3, type: follower, pose: [4.0, 36.0, 0.0]}
  - {id: F7_2, type: follower, pose: [2.0, 36.0, 0.0]}
  - {id: F7_1, type: follower, pose: [0.0, 36.0, 0.0]}
  - {id: L7, type: leader, pose: [14.0, 36.0, 0.0]}
  # row 8: 8 follower(s), leader at x = 16
  - {id: F8_8, type: follower, pose: [14.0, 42.0, 0.0]}
  - {id: F8_7, type: follower, pose: [12.0, 42.0, 0.0]}
  - {id: F8_6, type: follower, pose: [10.0, 42.0, 0.0]}
  - {id: F8_5, type: follower, pose: [8.0, 42.0, 0.0]}
  - {id: F8_4, type: follower, pose: [6.0, 42.0, 0.0]}
  - {id: F8_3, type: follower, pose: [4.0, 42.0, 0.0]}
  - {id: F8_2, type: follower, pose: [2.0, 42.0, 0.0]}
  - {id: F8_1, type: follower, pose: [0.0, 42.0, 0.0]}
  - {id: L8, type: leader, pose: [16.0, 42.0, 0.0]}
  # row 9: 9 follower(s), leader at x = 18
  - {id: F9_9, type: follower, pose: [16.0, 48.0, 0.0]}
  - {id: F9_8, type: follower, pose: [14.0, 48.0, 0.0]}
  - {id: F9_7, type: follower, pose: [12.0, 48.0, 0.0]}
  - {id: F9_6, type: follower, pose: [10.0, 48.0, 0.0]}
  - {id: F9_5, type: follower, pose: [8.0, 48.0, 0.0]}
  - {id: F9_4, type: follower, pose: [6.0, 48.0, 0.0]}
  - {id: F9_3, type: follower, pose: [4.0, 48.0, 0.0]}
  - {id: F9_2, type: follower, pose: [2.0, 48.0, 0.0]}
  - {id: F9_1, type: follower, pose: [0.0, 48.0, 0.0]}
  - {id: L9, type: leader, pose: [18.0, 48.0, 0.0]}
tasks:
  - {id: nav_line1, type: navigate, value: 1000, params: {robot: F1_1, goal: [30, 0.0]}}
  - {id: nav_line2, type: navigate, value: 1000, params: {robot: F2_1, goal: [30, 6.0]}}
  - {id: nav_line3, type: navigate, value: 1000, params: {robot: F3_1, goal: [30, 12.0]}}
  - {id: nav_line4, type: navigate, value: 1000, params: {robot: F4_1, goal: [30, 18.0]}}
  - {id: nav_line5, type: navigate, value: 1000, params: {robot: F5_1, goal: [30, 24.0]}}
  - {id: nav_line6, type: navigate, value: 1000, params: {robot: F6_1, goal: [30, 30.0]}}
  - {id: nav_line7, type: navigate, value: 1000, params: {robot: F7_1, goal: [30, 36.0]}}
  - {id: nav_line8, type: navigate, value: 1000, params: {robot: F8_1, goal: [30, 42.0]}}
  - {id: nav_line9, type: navigate, value: 1000, params: {robot: F9_1, goal: [30, 48.0]}}
allocation: {method: iq-asymtre, params: {reliability: 1, max_states: 20000}}
expect:
  - {task: nav_line1, robots: [F1_1, L1]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line1, score: {approx: 0.7500000000, tol: 1.0e-9}}  # Fig. 5: 0.75^1
  - {task: nav_line2, robots: [F2_2, F2_1, L2]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line2, score: {approx: 0.5625000000, tol: 1.0e-9}}  # Fig. 5: 0.75^2
  - {task: nav_line3, robots: [F3_3, F3_2, F3_1, L3]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line3, score: {approx: 0.4218750000, tol: 1.0e-9}}  # Fig. 5: 0.75^3
  - {task: nav_line4, robots: [F4_4, F4_3, F4_2, F4_1, L4]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line4, score: {approx: 0.3164062500, tol: 1.0e-9}}  # Fig. 5: 0.75^4
  - {task: nav_line5, robots: [F5_5, F5_4, F5_3, F5_2, F5_1, L5]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line5, score: {approx: 0.2373046875, tol: 1.0e-9}}  # Fig. 5: 0.75^5
  - {task: nav_line6, robots: [F6_6, F6_5, F6_4, F6_3, F6_2, F6_1, L6]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line6, score: {approx: 0.1779785156, tol: 1.0e-9}}  # Fig. 5: 0.75^6
  - {task: nav_line7, robots: [F7_7, F7_6, F7_5, F7_4, F7_3, F7_2, F7_1, L7]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line7, score: {approx: 0.1334838867, tol: 1.0e-9}}  # Fig. 5: 0.75^7
  - {task: nav_line8, robots: [F8_8, F8_7, F8_6, F8_5, F8_4, F8_3, F8_2, F8_1, L8]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line8, score: {approx: 0.1001129150, tol: 1.0e-9}}  # Fig. 5: 0.75^8
  - {task: nav_line9, robots: [F9_9, F9_8, F9_7, F9_6, F9_5, F9_4, F9_3, F9_2, F9_1, L9]}  # Fig. 4: the grand coalition of the row
  - {task: nav_line9, score: {approx: 0.0750846863, tol: 1.0e-9}}  # Fig. 5: 0.75^9
