# Zhang and Parker, section IV-B, Table II, configuration 9: Foll. Enab.
# 4/4, Exec. 11, Exec. n.s.a 9, Feas. 3824 (3825, see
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
name: zhang_parker_table2_conf9
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [2.69, 0.14, -3.03]}
  - {id: L2, type: leader, pose: [8.02, 4.18, 0.68]}
  - {id: L3, type: leader, pose: [3.78, 9.97, 1.01]}
  - {id: L4, type: leader, pose: [11.68, 9.95, -1.48]}
  - {id: L5, type: leader, pose: [11.26, 1.56, -1.1]}
  - {id: L6, type: leader, pose: [6.55, 6.86, 2.79]}
  - {id: L7, type: leader, pose: [10.06, 2.79, 0.23]}
  - {id: L8, type: leader, pose: [2.95, 4.22, -0.62]}
  - {id: F1, type: follower, pose: [8.49, 6.12, -0.61]}
  - {id: F2, type: follower, pose: [1.38, 9.38, -0.98]}
  - {id: F3, type: follower, pose: [5.07, 2.64, -2.34]}
  - {id: F4, type: follower, pose: [9.03, 8.35, 1.93]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 11}}                 # Table II: Exec. 11
  - {params: {k: 3}, stats: {feasible: 192, executable: 9}}  # Table II: Exec. n.s.a 9
