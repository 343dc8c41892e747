# Zhang and Parker, section IV-C, Fig. 8 (a)-(d), in physics: a task with no
# executable coalition gets one through a partial-order plan (find-entity).
#
# Reconstructed as in zhang_parker_fig8.yaml (the figure is lost in the
# extracted text): three follower-leader pairs 4.5 m apart in y (beyond the fiducials' 4 m); in the top two
# the follower faces its leader 2 m ahead; at the bottom F3 faces away from
# L3 (2 m behind it) and L3 faces away from F3, so neither sees the other.
# Every robot has the paper's laser fiducial (4 m, 180 degrees in front),
# leaders localize by gps; followers dead-reckon on odometry between fixes.
#
# What happens, as in the paper's four panels:
#   (a) t = 0: three tasks are announced (Easy Auction); the live round sees
#       through the fiducial model: F1 sees L1, F2 sees L2, F3 sees nobody.
#   (b) nav_F1 -> {F1, L1} and nav_F2 -> {F2, L2} start navigating; nav_F3
#       has no bid; in the IMS Auction F3 requests find-entity for L3 (its own
#       fiducial, cheaper than L3 searching), the plan step of Result::plan.
#   (c) the live loop makes find-entity:F3->L3 a task of its own, awarded to
#       F3 (behaviors/find_entity: F3 turns until its fiducial sees L3 and
#       faces it); nav_F3 waits (task_waiting), it is not re-offered.
#   (d) the search is judged in the world (F3's fiducial sees L3), nav_F3 is
#       announced again, a round finds {F3, L3} executable, and F3 navigates
#       behind L3.
# Goals: each leader to x = 9 on its row, its follower 1.2 m behind it (the
# navigate behavior's line spacing), followers' positions checked in the world.
#
# Differs from the paper: the execution times under the subfigures (the
# paper's distributed processes) are not reproduced; the potential leader is
# "easily found" here as in the paper (2 m behind the follower, found by the
# follower's first turn on the spot).
name: zhang_parker_fig8_live
world:
  arena: {width: 12, height: 12}
seed: 8
duration: 18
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
  - {id: F1, type: follower, pose: [1.5, 10.5, 0.0]}
  - {id: L1, type: leader,   pose: [3.5, 10.5, 0.0]}
  - {id: F2, type: follower, pose: [1.5, 6.0, 0.0]}
  - {id: L2, type: leader,   pose: [3.5, 6.0, 0.0]}
  - {id: F3, type: follower, pose: [1.5, 1.5, 3.141592653589793]}
  - {id: L3, type: leader,   pose: [3.5, 1.5, 0.0]}
tasks:
  - {id: nav_F1, type: navigate, value: 40, goal: [9, 10.5], deadline: 17, params: {robot: F1}}
  - {id: nav_F2, type: navigate, value: 40, goal: [9, 6], deadline: 17, params: {robot: F2}}
  - {id: nav_F3, type: navigate, value: 40, goal: [9, 1.5], deadline: 17, params: {robot: F3}}
allocation: {method: iq-asymtre}
render: {snapshots_at: [0.5, 3, 6]}
expect:
  # Fig. 8(b): the Easy Auction's two coalitions, formed from live sightings.
  - {task: nav_F1, outcome: succeeded}
  - {task: nav_F1, robots: [F1, L1]}
  - {task: nav_F2, outcome: succeeded}
  - {task: nav_F2, robots: [F2, L2]}
  # Fig. 8(c): the information task, carried out by F3 and judged in the world.
  - {task: "find-entity:F3->L3", outcome: succeeded}
  # Fig. 8(d): F3 now sees L3, bids, and navigates behind it.
  - {task: nav_F3, outcome: succeeded}
  - {task: nav_F3, robots: [F3, L3]}
  - {robot: L1, position: [9.0, 10.5], within: 0.4}
  - {robot: F1, position: [7.8, 10.5], within: 0.5}
  - {robot: L2, position: [9.0, 6.0], within: 0.4}
  - {robot: F2, position: [7.8, 6.0], within: 0.5}
  - {robot: L3, position: [9.0, 1.5], within: 0.4}
  - {robot: F3, position: [7.8, 1.5], within: 0.5}
