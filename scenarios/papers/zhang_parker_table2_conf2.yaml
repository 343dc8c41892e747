# Zhang and Parker, section IV-B, Table II, configuration 2: Foll. Enab.
# 3/4, Exec. 13, Exec. n.s.a 9, Feas. 3824 (3825, see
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
name: zhang_parker_table2_conf2
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [6.0, 1.85, -0.15]}
  - {id: L2, type: leader, pose: [2.83, 8.27, 1.84]}
  - {id: L3, type: leader, pose: [10.48, 9.76, -2.6]}
  - {id: L4, type: leader, pose: [2.57, 6.53, 2.01]}
  - {id: L5, type: leader, pose: [11.7, 3.72, -0.73]}
  - {id: L6, type: leader, pose: [2.94, 6.01, -1.8]}
  - {id: L7, type: leader, pose: [8.68, 4.42, -2.76]}
  - {id: L8, type: leader, pose: [2.5, 10.01, -2.05]}
  - {id: F1, type: follower, pose: [8.05, 7.9, 3.1]}
  - {id: F2, type: follower, pose: [10.56, 0.32, 2.3]}
  - {id: F3, type: follower, pose: [10.15, 11.37, 0.6]}
  - {id: F4, type: follower, pose: [9.74, 1.13, -0.32]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 13}}                 # Table II: Exec. 13
  - {params: {k: 3}, stats: {feasible: 192, executable: 9}}  # Table II: Exec. n.s.a 9
