# Zhang and Parker, section IV-B, Fig. 6, in physics: four spatially
# separated groups of one follower and two leaders; coalitions form within
# the groups, from what the robots' fiducials see, and carry out their tasks.
#
# Reconstructed as in zhang_parker_fig6_table2.yaml (the figure is lost in
# the extracted text), on a smaller floor: the groups sit 9 m apart in x and
# 8 m in y (far beyond the fiducials' 4 m); in each, the follower faces +x
# with its two leaders 2 m ahead and 1 m to either side, the upper leader
# facing the lower one. Every robot has the paper's laser fiducial (4 m, 180
# degrees in front), leaders localize by gps. Each follower's task is to
# localize and navigate to a goal 6 m ahead (the paper: "achieve a
# localization capability"; here the localization is used to get somewhere).
#
# The live round asks the sensors' fiducial model which robot sees which: a
# follower sees its own two leaders only (2.24 m at 26.6 degrees, quality
# (1 - (2.24/4)^2)(1 - (26.6/90)^2) = 0.63), so of the 3825 feasible
# coalitions (any leader with any follower) only those within a group are
# executable (Table II, Fig. 6: 12), and each follower's best is with one of
# its own leaders: {F, La} and {F, Lb} tie, the first listed wins, with
# coalition quality 0.6276 x 0.8 (the CS reliability) = 0.5021. The pair
# then navigates: the leader to the goal, the follower 1.2 m behind it,
# localizing through the leader's pose (by message) and its own fiducial
# sighting of the leader. The second leader of each group stays where it is.
#
# Differs from the paper: Table II's counts are checked without physics by
# zhang_parker_fig6_table2.yaml; here the allocation is checked by the
# coalitions the live rounds formed.
name: zhang_parker_fig6_live
world:
  arena: {width: 18, height: 13}
seed: 6
duration: 14
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:
    body: {shape: box, size: [0.45, 0.38]}
    color: [40, 90, 220]
    devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]
  follower:
    body: {shape: box, size: [0.45, 0.38]}
    color: [220, 50, 40]
    devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]
robots:
  # group 1 at (1.5, 2.5)
  - {id: F1,  type: follower, pose: [1.5, 2.5, 0.0]}
  - {id: L1a, type: leader,   pose: [3.5, 3.5, -1.5707963267948966]}
  - {id: L1b, type: leader,   pose: [3.5, 1.5, 0.0]}
  # group 2 at (10.5, 2.5)
  - {id: F2,  type: follower, pose: [10.5, 2.5, 0.0]}
  - {id: L2a, type: leader,   pose: [12.5, 3.5, -1.5707963267948966]}
  - {id: L2b, type: leader,   pose: [12.5, 1.5, 0.0]}
  # group 3 at (1.5, 10.5)
  - {id: F3,  type: follower, pose: [1.5, 10.5, 0.0]}
  - {id: L3a, type: leader,   pose: [3.5, 11.5, -1.5707963267948966]}
  - {id: L3b, type: leader,   pose: [3.5, 9.5, 0.0]}
  # group 4 at (10.5, 10.5)
  - {id: F4,  type: follower, pose: [10.5, 10.5, 0.0]}
  - {id: L4a, type: leader,   pose: [12.5, 11.5, -1.5707963267948966]}
  - {id: L4b, type: leader,   pose: [12.5, 9.5, 0.0]}
tasks:
  - {id: nav_F1, type: navigate, value: 100, goal: [7.5, 3.5], deadline: 13, params: {robot: F1}}
  - {id: nav_F2, type: navigate, value: 100, goal: [16.5, 3.5], deadline: 13, params: {robot: F2}}
  - {id: nav_F3, type: navigate, value: 100, goal: [7.5, 11.5], deadline: 13, params: {robot: F3}}
  - {id: nav_F4, type: navigate, value: 100, goal: [16.5, 11.5], deadline: 13, params: {robot: F4}}
allocation: {method: iq-asymtre}
render: {snapshots_at: [2]}
expect:
  - {task: nav_F1, outcome: succeeded}
  - {task: nav_F1, robots: [F1, L1a]}
  - {task: nav_F1, score: {approx: 0.5020819668, tol: 1.0e-6}}
  - {robot: L1a, position: [7.5, 3.5], within: 0.4}
  - {robot: F1, position: [6.3, 3.5], within: 0.5}
  - {robot: L1b, displacement: {max: 0.01}}
  - {task: nav_F2, outcome: succeeded}
  - {task: nav_F2, robots: [F2, L2a]}
  - {task: nav_F2, score: {approx: 0.5020819668, tol: 1.0e-6}}
  - {robot: L2a, position: [16.5, 3.5], within: 0.4}
  - {robot: F2, position: [15.3, 3.5], within: 0.5}
  - {robot: L2b, displacement: {max: 0.01}}
  - {task: nav_F3, outcome: succeeded}
  - {task: nav_F3, robots: [F3, L3a]}
  - {task: nav_F3, score: {approx: 0.5020819668, tol: 1.0e-6}}
  - {robot: L3a, position: [7.5, 11.5], within: 0.4}
  - {robot: F3, position: [6.3, 11.5], within: 0.5}
  - {robot: L3b, displacement: {max: 0.01}}
  - {task: nav_F4, outcome: succeeded}
  - {task: nav_F4, robots: [F4, L4a]}
  - {task: nav_F4, score: {approx: 0.5020819668, tol: 1.0e-6}}
  - {robot: L4a, position: [16.5, 11.5], within: 0.4}
  - {robot: F4, position: [15.3, 11.5], within: 0.5}
  - {robot: L4b, displacement: {max: 0.01}}
