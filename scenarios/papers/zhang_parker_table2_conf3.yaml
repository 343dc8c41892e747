# Zhang and Parker, section IV-B, Table II, configuration 3: Foll. Enab.
# 2/4, Exec. 3, Exec. n.s.a 3, Feas. 3824 (3825, see
# zhang_parker_fig6_table2.yaml), Feas. n.s.a 192.
#
# Reconstructed: the paper generates 10 random configurations of 8 leaders
# and 4 followers and shows two (Fig. 7); their positions are lost. These
# positions are a random configuration (uniform in a 12 m square, random
# headings, robots >= 0.5 m apart, no sighting at the edge of range or field
# of view) drawn until its counts matched this row of Table II, so the row is
# reproduced by a configuration of the same kind, not the same configuration.
# Counted as in zhang_parker_fig6_table2.yaml: distinct robot sets that some
# potential solution of a follower's localize task uses exactly, now.
name: zhang_parker_table2_conf3
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [0.44, 10.2, -2.42]}
  - {id: L2, type: leader, pose: [4.29, 6.4, -0.0]}
  - {id: L3, type: leader, pose: [6.94, 6.21, 0.72]}
  - {id: L4, type: leader, pose: [8.97, 10.79, -0.07]}
  - {id: L5, type: leader, pose: [10.76, 8.2, -2.43]}
  - {id: L6, type: leader, pose: [5.96, 6.59, -0.56]}
  - {id: L7, type: leader, pose: [8.0, 8.19, -2.54]}
  - {id: L8, type: leader, pose: [11.9, 1.26, 0.45]}
  - {id: F1, type: follower, pose: [10.51, 2.38, 2.25]}
  - {id: F2, type: follower, pose: [0.25, 6.97, -0.03]}
  - {id: F3, type: follower, pose: [5.01, 0.43, 1.17]}
  - {id: F4, type: follower, pose: [1.63, 10.07, -2.68]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 3}}                 # Table II: Exec. 3
  - {params: {k: 3}, stats: {feasible: 192, executable: 3}}  # Table II: Exec. n.s.a 3
