# Zhang and Parker, section IV-B, Table II, configuration 4: Foll. Enab.
# 2/4, Exec. 5, Exec. n.s.a 3, Feas. 3824 (3825, see
# zhang_parker_fig6_table2.yaml), Feas. n.s.a 192.
#
# Reconstructed: the paper generates 10 random configurations of 8 leaders
# and 4 followers and shows two (Fig. 7); their positions are lost. These
# positions are built by hand to match this row of Table II: F1 sees L1,
# and L1..L4 stand in a line 2.2 m apart, each seeing the next (chains of 2..5
# robots); F2 sees L5; the rest see no one.
# Counted as in zhang_parker_fig6_table2.yaml: distinct robot sets that some
# potential solution of a follower's localize task uses exactly, now.
name: zhang_parker_table2_conf4
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [2.2, 0, 0]}
  - {id: L2, type: leader, pose: [4.4, 0, 0]}
  - {id: L3, type: leader, pose: [6.6, 0, 0]}
  - {id: L4, type: leader, pose: [8.8, 0, 0]}
  - {id: L5, type: leader, pose: [2.2, 10, 0]}
  - {id: L6, type: leader, pose: [30, 0, 0]}
  - {id: L7, type: leader, pose: [30, 10, 0]}
  - {id: L8, type: leader, pose: [30, 20, 0]}
  - {id: F1, type: follower, pose: [0, 0, 0]}
  - {id: F2, type: follower, pose: [0, 10, 0]}
  - {id: F3, type: follower, pose: [20, 0, 0]}
  - {id: F4, type: follower, pose: [20, 10, 0]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 5}}                 # Table II: Exec. 5
  - {params: {k: 3}, stats: {feasible: 192, executable: 3}}  # Table II: Exec. n.s.a 3
