# Chen, Yan, Chen, Sun, "Resource Constrained Multirobot Task Allocation with a
# Leader-Follower Coalition Method", section V: 10 heterogeneous robots, 3 tasks
# (Tables I and II), leader-follower and the exhaustive comparison.
#
# Units. The paper gives normalised values (p_l)_{i,k} in [0, 1]; this file gives
# raw values with the paper's maxima (p_l)_k: arm lift 8 kg, bumper push 20 kg,
# container carry 60 kg, camera view angle 180 deg, view distance 6 m, sampling
# 10 frames/s. "0.33" is read as 20 kg for containers (1/3 of 60) and 3.3 frames/s
# for the camera rate. Eq. 8 is compared in raw units.
#
# What the extraction kept (Table I, Table II) is used as printed. What it lost,
# and how it was reconstructed:
#  - Camera values of r7, r8, r9 (Table II cells empty). Chosen so that the
#    paper's printed utilities follow from eq. 9-11:
#      r8: (0.5, 0.5, 0.33): with it, eq. 11 over the paper's SC_10(t1) set
#          {r10; r1, r5, r8} gives 1.5518 (paper 1.55);
#      r7: (0.6, 0.6, 0.7): then u_8^SC(t1) = 1.4785 (paper 1.48);
#      r9: (0.45, 0.4, 0.4): then u_5^SC(t2) = u_9^SC(t2) = 0.6915 (paper 0.7),
#          and below r5 and r8 in B.3.3's order, as SC_10(t1) needs.
#    Each meets t1's and t2's camera minimum (0.4, 0.4, 0.33) by eq. 8: r7, r8 and
#    r9 must, since r7 and r8 serve t1 and r9 leads a coalition for t2.
#  - Positions (the paper gives none; only the preliminary coalitions and Fig. 2's
#    idea of a circle of radius d). Placed in metres with d = 3 m so that the
#    listed preliminary coalitions come out, except where the lists contradict
#    each other (below): left cluster r2 r3 r4 around r6; r10 and r1 between; r5
#    r7 r8 r9 on the right.
#
# Where the paper disagrees with itself or with its formulas (the formulas win;
# both are reported):
#  1. Leaders for t1. The text says r1, r8, r10 lead; the list prints "C_6(t1)"
#     with r1 among its followers. r1's arm is 0.375 (3 kg) < t1's 0.625 (5 kg),
#     so by eq. 8 it is not useful and A.1 does not nominate it (the paper applies
#     exactly this to r2's camera for t2); r6 has no arm at all. This file gives
#     two preliminary coalitions for t1, C_8 and C_10. The printed C_6(t1)
#     membership {r4, r3, r1, r2, r10} is still honoured by the positions; it
#     fails for lack of useful cameras (only r4's qualifies) either way, as the
#     paper says, so the allocation is unaffected.
#  2. SC_10(t1). The paper lists r6 (container 1.0 = 60 kg) in C_10(t1) - and r6
#     near r10 again in C_6(t1) and C_6(t3) - but submits SC_10 = {r10; r1, r5,
#     r8} with u = 1.55, taking r1's container (utility 0.9 * f(0.5) = 0.354).
#     B.3.2-B.3.3 take r6's (0.9 * f(1) = 0.569) instead. With r6 near r10 as
#     listed three times, SC_10(t1) = {r10; r5, r6, r8} with u = 1.7666 here.
#     Both are 4 robots, SC_8 (3 robots) wins by (15) in both readings.
#  3. r10's distances. C_10(t1) puts r5 and r9 within d of r10, C_5(t2) and
#     C_9(t2) leave r10 out though it is still free; C_10(t1) leaves r2 out, C_2(t3)
#     has r10. No placement does both. t1's lists are kept (they decide t1), so
#     here C_5(t2) = {r5; r9, r10}, C_9(t2) = {r9; r5, r10} and C_2(t3) = {r2; r3,
#     r4, r6}. r10 holds only an arm, which t2 and t3 do not need, so no submitted
#     coalition or utility changes.
#  4. The exhaustive comparison. Over every subset of the free robots (scope:
#     all), the optimum of (15) is not the published one: t1 -> {r3, r4, r8}
#     (r3's container and r4's camera beat r1's and r7's, u = 1.7026), and then
#     t2 -> {r5, r7}, t3 -> {r1, r2, r6, r9}. Even with t1 fixed as published, t2
#     would go to {r4, r5} (r4's camera 0.75, 1, 0.33 is free and useful). The
#     published exhaustive result is reproduced when the search keeps the
#     leader-follower structure (every member within d of a leader holding the
#     key resource), exhaustive-15's default scope: monitoring.
#
# Utilities this file gives (eq. 9-11; paper's value in brackets):
#   t1: SC_8 {r8; r1, r7} 1.4785 [1.48], SC_10 {r10; r5, r6, r8} 1.7666 [1.55, {r10; r1, r5, r8}]
#   t2: SC_5 {r5; r9} 0.6915 [0.7], SC_9 {r9; r5} 0.6915 [0.7]; tie, (15) takes the lower leader r5
#   t3: SC_2 {r2; r3, r4, r6} 2.4406 [2.44], SC_6 {r6; r2, r3, r4} 2.2604 [2.26]
name: chen2011_section5
resource_space:
  arm:       {rarity: 1, attributes: {lift: {max: 8, combine: sum}}}
  bumper:    {rarity: 2, attributes: {push: {max: 20, combine: sum}}}
  container: {rarity: 3, attributes: {carry: {max: 60, combine: sum}}}
  camera:    {rarity: 4, attributes: {fov: {max: 180, combine: max}, range: {max: 6, combine: max}, rate: {max: 10, combine: max}}}
robots:
  # Table II: normalised values in the comments.
  - {id: r1, devices: [{kind: arm, lift: 3}, {kind: container, carry: 30}], pose: [2.5, 1.2, 0.0]}          # arm 0.375, container 0.5
  - {id: r2, devices: [{kind: bumper, push: 20}, {kind: camera, fov: 45, range: 1.5, rate: 10}], pose: [-2.0, 0.3, 0.0]}  # bumper 1, camera 0.25 0.25 1
  - {id: r3, devices: [{kind: container, carry: 60}], pose: [-1.5, -1.0, 0.0]}                            # container 1
  - {id: r4, devices: [{kind: camera, fov: 135, range: 6, rate: 3.3}], pose: [-1.5, 1.5, 0.0]}             # camera 0.75 1 0.33
  - {id: r5, devices: [{kind: container, carry: 20}, {kind: camera, fov: 72, range: 2.4, rate: 5}], pose: [3.75, -1.5, 0.0]}  # container 0.33, camera 0.4 0.4 0.5
  - {id: r6, devices: [{kind: bumper, push: 12}, {kind: container, carry: 60}], pose: [0.0, 0.0, 0.0]}     # bumper 0.6, container 1
  - {id: r7, devices: [{kind: camera, fov: 108, range: 3.6, rate: 7}], pose: [7.0, 0.5, 0.0]}              # camera lost; reconstructed 0.6 0.6 0.7
  - {id: r8, devices: [{kind: arm, lift: 5}, {kind: camera, fov: 90, range: 3, rate: 3.3}], pose: [5.0, 0.0, 0.0]}  # arm 0.625; camera lost, reconstructed 0.5 0.5 0.33
  - {id: r9, devices: [{kind: bumper, push: 6}, {kind: camera, fov: 81, range: 2.4, rate: 4}], pose: [3.75, -2.5, 0.0]}  # bumper 0.3; camera lost, reconstructed 0.45 0.4 0.4
  - {id: r10, devices: [{kind: arm, lift: 8}], pose: [2.5, 0.0, 0.0]}                                     # arm 1
tasks:
  # Table I: N_j counts, PS_j minima (normalised in the comments), A_j = lambda_{j,k}.
  # Assigned sequentially t1, t2, t3: priorities 3, 2, 1.
  - id: t1                    # area search and object manipulation; key resource: arm
    priority: 3
    value: 1
    needs:
      - {kind: arm, count: 1, min: {lift: 5}, weight: 1.0}                              # 0.625
      - {kind: container, count: 1, min: {carry: 30}, weight: 0.9}                      # 0.5
      - {kind: camera, count: 2, min: {fov: 72, range: 2.4, rate: 3.3}, weight: 0.8}    # 0.4 0.4 0.33
  - id: t2                    # area exploration; key resource: camera
    priority: 2
    value: 1
    needs:
      - {kind: camera, count: 2, min: {fov: 72, range: 2.4, rate: 3.3}, weight: 1.0}    # 0.4 0.4 0.33
  - id: t3                    # cargo transportation; key resource: bumper
    priority: 1
    value: 1
    needs:
      - {kind: bumper, count: 1, min: {push: 12}, weight: 1.0}                          # 0.6
      - {kind: container, count: 2, min: {carry: 20}, weight: 0.9}                      # 0.33
      - {kind: camera, count: 2, min: {fov: 36, range: 1.2, rate: 3.3}, weight: 0.8}    # 0.2 0.2 0.33
allocation: {method: leader-follower, params: {monitoring_distance: 3}}
expect:
  # Section V, the leader-follower result ("The simulation results are summarized").
  - {task: t1, robots: [r1, r7, r8]}
  - {task: t1, leader: r8}
  - {task: t1, score: {approx: 1.4785, tol: 0.001}}    # paper u_8^SC(t1) = 1.48
  - {task: t2, robots: [r5, r9]}
  - {task: t2, leader: r5}
  - {task: t2, score: {approx: 0.6915, tol: 0.001}}    # paper u_5^SC(t2) = 0.7
  - {task: t3, robots: [r2, r3, r4, r6]}
  - {task: t3, leader: r2}
  - {task: t3, score: {approx: 2.4406, tol: 0.001}}    # paper u_2^SC(t3) = 2.44
  # Section V, the exhaustive comparison: "the same as the results of the leader-follower".
  - {method: exhaustive-15, task: t1, robots: [r1, r7, r8]}
  - {method: exhaustive-15, task: t2, robots: [r5, r9]}
  - {method: exhaustive-15, task: t3, robots: [r2, r3, r4, r6]}
  - {method: exhaustive-15, task: t3, score: {approx: 2.4406, tol: 0.001}}
  # Not in the paper: without the monitoring-distance structure (note 4 above).
  - {method: exhaustive-15, params: {scope: all}, task: t1, robots: [r3, r4, r8]}
  - {method: exhaustive-15, params: {scope: all}, task: t2, robots: [r5, r7]}
  - {method: exhaustive-15, params: {scope: all}, task: t3, robots: [r1, r2, r6, r9]}
