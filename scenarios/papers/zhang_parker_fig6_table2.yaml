# Zhang and Parker, "Task Allocation with Executable Coalitions in Multirobot
# Tasks", section IV-B, Fig. 6 and the first row of Table II: executable
# versus feasible coalitions.
#
# Reconstructed: the figure's positions are lost in the extracted text. The
# text says: 8 leaders and 4 followers, four spatially separated groups of one
# follower and two leaders each, every robot with a laser fiducial sensor of
# 4 m and 180 degrees in front, leaders with localization. Here the groups sit
# at the corners of a 15 m square (far beyond 4 m from one another); in each,
# the follower faces +x with its two leaders 2 m ahead and 1 m to either side;
# the upper leader faces the lower one (2 m away), so the two leaders link.
# Each follower's task is to localize (the paper's "achieve a localization
# capability"), one task per follower.
#
# What IQ-ASyMTRe counts (section IV-B, Table II): a coalition is a set of
# robots that some potential solution of a follower's task uses exactly; it
# is feasible when the robots' sensors could supply it in some configuration,
# executable when they do now. Per group: {F, La}, {F, Lb} and the chain
# {F, La, Lb} (F sees La, La sees Lb) are executable: 12 in all, for any size
# and for size <= 3 (Table II, Fig. 6: Exec. 12, Exec. n.s.a 12, 4/4 enabled).
#
# Differs from the paper: Table II lists 3824 feasible coalitions for any size.
# A set is feasible iff it holds a leader and a follower, and there are
# (2^8 - 1)(2^4 - 1) = 3825 such sets; the paper's 3824 is 2^12 - 2^8 - 2^4,
# inclusion-exclusion without adding back the empty set. We trust the formula:
# 3825. For size <= 3 both agree: 8*4 + C(8,2)*4 + 8*C(4,2) = 192.
name: zhang_parker_fig6_table2
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  # group 1 at (0, 0)
  - {id: F1,  type: follower, pose: [0.0, 0.0, 0.0]}
  - {id: L1a, type: leader,   pose: [2.0, 1.0, -1.5707963267948966]}
  - {id: L1b, type: leader,   pose: [2.0, -1.0, 0.0]}
  # group 2 at (15, 0)
  - {id: F2,  type: follower, pose: [15.0, 0.0, 0.0]}
  - {id: L2a, type: leader,   pose: [17.0, 1.0, -1.5707963267948966]}
  - {id: L2b, type: leader,   pose: [17.0, -1.0, 0.0]}
  # group 3 at (0, 15)
  - {id: F3,  type: follower, pose: [0.0, 15.0, 0.0]}
  - {id: L3a, type: leader,   pose: [2.0, 16.0, -1.5707963267948966]}
  - {id: L3b, type: leader,   pose: [2.0, 14.0, 0.0]}
  # group 4 at (15, 15)
  - {id: F4,  type: follower, pose: [15.0, 15.0, 0.0]}
  - {id: L4a, type: leader,   pose: [17.0, 16.0, -1.5707963267948966]}
  - {id: L4b, type: leader,   pose: [17.0, 14.0, 0.0]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 12}}                 # Table II, Fig. 6: Feas. 3824 (see above), Exec. 12
  - {params: {k: 3}, stats: {feasible: 192, executable: 12}}  # Table II, Fig. 6: Feas. n.s.a 192, Exec. n.s.a 12
  # Each follower localizes through a leader of its own group (the two are
  # equally good; the tie goes to the first listed).
  - {task: loc_F1, robots: [F1, L1a]}
  - {task: loc_F2, robots: [F2, L2a]}
  - {task: loc_F3, robots: [F3, L3a]}
  - {task: loc_F4, robots: [F4, L4a]}
