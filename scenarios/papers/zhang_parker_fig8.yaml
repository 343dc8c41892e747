# Zhang and Parker, section IV-C, Fig. 8: a task with no executable coalition.
#
# Reconstructed: the figure is lost in the extracted text. The text says:
# three tasks, each for one follower to localize and navigate to a goal; the
# bottom follower has no leader in its sight; "for simplicity, we configure
# the potential leader to be easily found". Here three follower-leader pairs
# stand 4 m apart in y; in the top two the follower faces its leader 2 m ahead;
# at the bottom, F3 faces away from L3 (2 m behind it), and L3 faces away from
# F3, so neither sees the other.
#
# Expected, as in Fig. 8 (a)-(c): the Easy Auction assigns nav_F1 to {F1, L1}
# and nav_F2 to {F2, L2}; F3 finds no executable coalition and bids nothing;
# in the IMS Auction F3 submits information task requests (find-entity) with
# F3 or L3 searching; F3's is cheaper (its own fiducial, one CS fewer), so the
# plan (Result::plan) is find-entity by F3 for L3, a precondition of nav_F3,
# which stays unassigned for now. Fig. 8(d) (F3 bidding once it sees L3) is a
# later allocation round; tests/allocation/iq_asymtre_test.cc turns F3 to face
# L3 and checks that nav_F3 is then assigned to {F3, L3}. The execution times
# under the subfigures are not reproduced (no physics here).
name: zhang_parker_fig8
resource_space:
  gps:      {rarity: 1, attributes: {}}
  fiducial: {rarity: 2, attributes: {fov: {max: 360, combine: max}, range: {max: 10, combine: max}}}
  comm:     {rarity: 3, attributes: {range: {max: 50, combine: max}}}
  odometry: {rarity: 4, attributes: {}}
robot_types:
  leader:   {devices: [{kind: gps}, {kind: fiducial, fov: 180, range: 4}, {kind: comm, range: 30}]}
  follower: {devices: [{kind: fiducial, fov: 180, range: 4}, {kind: odometry}, {kind: comm, range: 30}]}
robots:
  - {id: F1, type: follower, pose: [0.0, 8.0, 0.0]}
  - {id: L1, type: leader,   pose: [2.0, 8.0, 0.0]}
  - {id: F2, type: follower, pose: [0.0, 4.0, 0.0]}
  - {id: L2, type: leader,   pose: [2.0, 4.0, 0.0]}
  - {id: F3, type: follower, pose: [0.0, 0.0, 3.141592653589793]}
  - {id: L3, type: leader,   pose: [2.0, 0.0, 0.0]}
tasks:
  - {id: nav_F1, type: navigate, value: 40, params: {robot: F1, goal: [10, 8]}}
  - {id: nav_F2, type: navigate, value: 40, params: {robot: F2, goal: [10, 4]}}
  - {id: nav_F3, type: navigate, value: 40, params: {robot: F3, goal: [10, 0]}}
allocation: {method: iq-asymtre}
expect:
  - {task: nav_F1, robots: [F1, L1]}   # Fig. 8(b)
  - {task: nav_F2, robots: [F2, L2]}   # Fig. 8(b)
  - {stats: {executable: 2}}           # only the top two followers have a coalition
  - {task: nav_F3, unassigned: true}   # Fig. 8(b): no bids; waits on find-entity:F3->L3 (Result::plan)
