# Mid-task fault, a follower line (Zhang and Parker's localization by a
# teammate): the follower F has no gps; it localizes through its leader L
# (L's gps pose by message and F's own fiducial sighting of L) and follows
# it to (8, 3). At t = 5 s, half way, the leader's drive dies in front of its
# follower. The monitor notices L's stalled drive; the method forms a new
# coalition from what F's fiducial sees now: the spare leader S, which F
# could not see from its start (5.6 m, beyond the fiducial's 4 m) but sees
# from half way. S leads F on to the goal, round the dead L.
name: fault_line_leader
world: {arena: {width: 10, height: 6}}
seed: 6
duration: 40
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
  - {id: F, type: follower, pose: [1.0, 3.0, 0.0]}
  - {id: L, type: leader,   pose: [2.5, 3.0, 0.0]}
  - {id: S, type: leader,   pose: [6.5, 1.6, 1.5707963267948966]}
tasks:
  - {id: nav_F, type: navigate, value: 100, goal: [8.0, 3.0], deadline: 38, params: {robot: F}}
allocation: {method: iq-asymtre}
faults:
  - {at: 5, robot: L, stop: true}
render: {snapshot_every: 5}
expect:
  - {task: nav_F, outcome: succeeded}
  - {robot: F, position: [8.0, 3.0], within: 1.6}   # 1.2 m behind its leader at the goal, from whichever side S led it in
  - {faults: {faults_detected: {min: 1, max: 1}, repairs: {min: 1}, completed_despite_faults: {min: 1}}}
  # F's filtered estimate (behaviors/localization_filter.h) against its true pose over the run,
  # through L, the dead reckoning round the fault and S: half a line slot's 0.5 m tolerance,
  # so the estimate alone cannot take a follower out of its slot (seeds 1-30: at most 0.05 m).
  - {task: nav_F, measured: {localization_rms_error: {max: 0.25}}}
