# Zhang and Parker, section IV-B, Table II, configuration 8: Foll. Enab.
# 4/4, Exec. 4, Exec. n.s.a 4, Feas. 3824 (3825, see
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
name: zhang_parker_table2_conf8
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [10.24, 4.65, 2.51]}
  - {id: L2, type: leader, pose: [2.08, 10.88, -0.49]}
  - {id: L3, type: leader, pose: [7.28, 6.36, -2.95]}
  - {id: L4, type: leader, pose: [8.22, 11.14, 1.2]}
  - {id: L5, type: leader, pose: [9.82, 2.89, 3.11]}
  - {id: L6, type: leader, pose: [10.52, 6.45, 2.07]}
  - {id: L7, type: leader, pose: [10.79, 8.47, 2.18]}
  - {id: L8, type: leader, pose: [5.0, 1.46, -3.06]}
  - {id: F1, type: follower, pose: [3.22, 4.16, -2.68]}
  - {id: F2, type: follower, pose: [5.78, 0.75, -2.48]}
  - {id: F3, type: follower, pose: [6.51, 1.21, -0.58]}
  - {id: F4, type: follower, pose: [0.58, 3.83, -2.67]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 4}}                 # Table II: Exec. 4
  - {params: {k: 3}, stats: {feasible: 192, executable: 4}}  # Table II: Exec. n.s.a 4
