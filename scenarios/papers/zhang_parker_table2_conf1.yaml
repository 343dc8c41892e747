# Zhang and Parker, section IV-B, Table II, configuration 1: Foll. Enab.
# 4/4, Exec. 33, Exec. n.s.a 17, Feas. 3824 (3825, see
# zhang_parker_fig6_table2.yaml), Feas. n.s.a 192.
#
# Reconstructed: the paper's 10 random configurations are lost (Fig. 7 shows
# two, without coordinates). Random placements in a square did not hit this
# row's counts within our search budget, so this file gives the sighting
# graph itself as an explicit visibility table: a random graph over 8
# leaders and 4 followers drawn until its counts matched the row. Each row
# is one fiducial sighting (quality 0.6, arbitrary: counts do not depend on
# it); there are no poses, so communication is unrestricted. This
# reproduces the row by a sighting graph of the same kind, not by the
# paper's configuration.
name: zhang_parker_table2_conf1
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: L1, type: leader}
  - {id: L2, type: leader}
  - {id: L3, type: leader}
  - {id: L4, type: leader}
  - {id: L5, type: leader}
  - {id: L6, type: leader}
  - {id: L7, type: leader}
  - {id: L8, type: leader}
  - {id: F1, type: follower}
  - {id: F2, type: follower}
  - {id: F3, type: follower}
  - {id: F4, type: follower}
visibility:
  - {observer: L2, device: fiducial, target: L4, quality: 0.6}
  - {observer: L3, device: fiducial, target: L8, quality: 0.6}
  - {observer: L4, device: fiducial, target: L6, quality: 0.6}
  - {observer: L4, device: fiducial, target: L7, quality: 0.6}
  - {observer: F1, device: fiducial, target: L4, quality: 0.6}
  - {observer: F2, device: fiducial, target: L4, quality: 0.6}
  - {observer: F4, device: fiducial, target: L4, quality: 0.6}
  - {observer: L5, device: fiducial, target: L7, quality: 0.6}
  - {observer: F1, device: fiducial, target: L5, quality: 0.6}
  - {observer: F4, device: fiducial, target: L6, quality: 0.6}
  - {observer: F3, device: fiducial, target: L8, quality: 0.6}
tasks:
  - {id: loc_F1, type: localize, value: 100, params: {robot: F1}}
  - {id: loc_F2, type: localize, value: 100, params: {robot: F2}}
  - {id: loc_F3, type: localize, value: 100, params: {robot: F3}}
  - {id: loc_F4, type: localize, value: 100, params: {robot: F4}}
allocation: {method: iq-asymtre}
expect:
  - {stats: {feasible: 3825, executable: 33}}                 # Table II: Exec. 33
  - {params: {k: 3}, stats: {feasible: 192, executable: 17}}  # Table II: Exec. n.s.a 17
