# Zhang and Parker, section IV-B, Table II, configuration 5: Foll. Enab.
# 2/4, Exec. 6, Exec. n.s.a 5, Feas. 3824 (3825, see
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
name: zhang_parker_table2_conf5
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader, pose: [8.02, 9.48, -0.5]}
  - {id: L2, type: leader, pose: [2.72, 8.19, 3.11]}
  - {id: L3, type: leader, pose: [9.99, 1.3, -0.29]}
  - {id: L4, type: leader, pose: [2.4, 8.9, 1.87]}
  - {id: L5, type: leader, pose: [4.35, 0.93, 0.78]}
  - {id: L6, type: leader, pose: [1.01, 6.79, 2.54]}
  - {id: L7, type: leader, pose: [1.15, 8.86, -2.62]}
  - {id: L8, type: leader, pose: [8.5, 4.59, -1.68]}
  - {id: F1, type: follower, pose: [0.04, 0.57, -2.13]}
  - {id: F2, type: follower, pose: [10.4, 4.64, 1.73]}
  - {id: F3, type: follower, pose: [7.27, 6.43, -2.87]}
  - {id: F4, type: follower, pose: [1.54, 2.04, -2.24]}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 6}}                 # Table II: Exec. 6
  - {params: {k: 3}, stats: {feasible: 192, executable: 5}}  # Table II: Exec. n.s.a 5
