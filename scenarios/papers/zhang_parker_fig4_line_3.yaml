# Zhang and Parker, section IV-A, Fig. 4 and 5, in physics: a line of 3
# follower(s) behind one leader at the front (the right); the last follower
# F1's task is to navigate, and so to localize.
#
# Reconstructed (the figure is lost in the extracted text): the robots stand
# on one line 2 m apart, all facing +x, the leader L at the front. Every
# robot has the paper's laser fiducial (4 m, 180 degrees in front); only L
# localizes by itself (gps). A follower's fiducial sees the robot right ahead
# of it (2 m, straight ahead: quality 1 - (2/4)^2 = 0.75 with the sensor
# model of sim/sensors.h, the paper's 0.75); the robot two ahead is both
# hidden behind the one between (each robot blocks the view of the robot
# behind it, Fig. 4) and at the edge of range. The live round asks the
# fiducial model, occlusion included, and IQ-ASyMTRe finds the only
# coalition: the grand coalition, the chain F1 <- F2 <- ... <- L, of quality
# 0.75^N (Fig. 5's red line; reliability 1: "we do not scale down the quality
# of information transferred"). The chain then executes: L drives 4 m to the
# goal, each follower localizes through the robot ahead (leader's pose by
# message, relative pose from its own fiducial) and stops 2 m behind it
# (numbers.spacing), so each follower ends at its own place behind the leader.
#
# One file per N = 1..9 (zhang_parker_fig4_line_N.yaml): a scenario is one
# team, and each run is cheap (about 0.2 s of wall time for 11 simulated
# seconds), so the whole sweep of Fig. 5 runs in physics. The allocation-only
# zhang_parker_fig5_line.yaml checks the nine qualities without physics.
# Differs from the paper: Fig. 5's blue line (the time the last follower
# needs to discover the coalition, wall-clock of the paper's processes) is
# not reproduced.
name: zhang_parker_fig4_line_3
world:
  arena: {width: 14.0, height: 4}
seed: 4
duration: 11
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
  - {id: L, type: leader, pose: [7.5, 2.0, 0.0]}
  - {id: F3, type: follower, pose: [5.5, 2.0, 0.0]}
  - {id: F2, type: follower, pose: [3.5, 2.0, 0.0]}
  - {id: F1, type: follower, pose: [1.5, 2.0, 0.0]}
tasks:
  - {id: nav_line, type: navigate, value: 1000, goal: [11.5, 2.0], deadline: 10, numbers: {spacing: 2.0}, params: {robot: F1}}
allocation: {method: iq-asymtre, params: {reliability: 1}}
render: {width: 640, height: 240, snapshots_at: [1]}
expect:
  # Fig. 4: the grand coalition; Fig. 5: its quality 0.75^3.
  - {task: nav_line, outcome: succeeded}
  - {task: nav_line, measured: {farthest_from_goal: {max: 0.4}, line_slot_error: {max: 0.5}}}  # true poses: the leader at the goal, each follower in its slot
  # Each follower's filtered estimate against its true pose over the run (the worst follower's
  # RMS): half the 0.5 m slot tolerance, so the estimate alone cannot take a follower out of
  # its slot (seeds 1-30: at most 0.11 m).
  - {task: nav_line, measured: {localization_rms_error: {max: 0.25}}}
  - {task: nav_line, robots: [F1, F2, F3, L]}
  - {task: nav_line, score: {approx: 0.4218750000, tol: 1.0e-6}}
  - {robot: L, position: [11.5, 2.0], within: 0.4}
  - {robot: F3, position: [9.5, 2.0], within: 0.5}
  - {robot: F2, position: [7.5, 2.0], within: 0.5}
  - {robot: F1, position: [5.5, 2.0], within: 0.5}
