# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-A, the fault-tolerance coefficient experiment, Fig. 4(a).
#
# Forty simulated robots, numbered 1 to 40 from right to left: r1-r20 small
# (5 units of force), r21-r33 medium (15), r34-r40 large (25). One
# box-pushing task requiring 55 units of force; every member needs a laser
# range finder and communication (robot_requires; mobility is omitted, every
# robot is mobile). k = 15, the 5% window, FTC of eq. 20-21 with
# w1 = w2 = 0.5 and lambda = 0.5.
#
# Reconstructed (not stated in the paper):
# - The task value is 55: one value unit per unit of force (the identity
#   evaluation function of section III-A); with it eq. 3 reproduces the
#   printed BCs (0.51, 0.91, 1).
# - cost_unused: 1 per unit of over-supplied force. Any cost above 0.55 keeps
#   over-supplied coalitions (60 units or more: value <= 50) out of the 5%
#   window (>= 52.25), so the window holds exactly the coalitions with 55
#   units: sizes 3, 5, 7, 9 and 11.
# - Ties (all exact coalitions have value 55) go to the smaller coalition,
#   then the lower robot numbers; robots of one type are interchangeable
#   (section IV-D, class_reduction: true, needed here: C(40, <= 15) is about
#   8.5e10 subsets), and a class contributes its lowest-numbered robots.
#
# Where the paper's FTC values disagree with eq. 20-21 (trusting the formulas):
# - Fig. 4(a) {R1, R34, R35}: paper BC 0.51, FTC 0.60; eq. 3: 0.507137,
#   eq. 20 with f(n): 0.642004.
# - Fig. 4(b) {R21, R22, R34}: paper BC 0.91, FTC 0.80; eq. 3: 0.912847;
#   eq. 20 with the decreasing size function -f(n) of the caption: 0.067989
#   (with +f(n): 0.844859). The paper's 0.60 and 0.80 both imply f(3) = 0.69,
#   i.e. lambda = 0.39, not the stated 0.5.
# - Fig. 4(c) {R1..R11}: paper FTC 0.996; eq. 20: 0.5 + 0.5 (1 - e^-5.5) = 0.997957.
# The memberships of all three figures agree with the paper.
# This file: Fig. 4(a), without the FTC (ranked by value, plain Shehory-Kraus).
name: vig_adams_ftc40_a
resource_space:
  laser: {rarity: 1}
  bumper: {rarity: 2, attributes: {force: {max: 25, combine: sum}}}
  comm: {rarity: 3}
robot_types:
  small: {devices: [{kind: bumper, force: 5}, {kind: laser}, {kind: comm}]}
  medium: {devices: [{kind: bumper, force: 15}, {kind: laser}, {kind: comm}]}
  large: {devices: [{kind: bumper, force: 25}, {kind: laser}, {kind: comm}]}
robots:
  - {id: r1, type: small}
  - {id: r2, type: small}
  - {id: r3, type: small}
  - {id: r4, type: small}
  - {id: r5, type: small}
  - {id: r6, type: small}
  - {id: r7, type: small}
  - {id: r8, type: small}
  - {id: r9, type: small}
  - {id: r10, type: small}
  - {id: r11, type: small}
  - {id: r12, type: small}
  - {id: r13, type: small}
  - {id: r14, type: small}
  - {id: r15, type: small}
  - {id: r16, type: small}
  - {id: r17, type: small}
  - {id: r18, type: small}
  - {id: r19, type: small}
  - {id: r20, type: small}
  - {id: r21, type: medium}
  - {id: r22, type: medium}
  - {id: r23, type: medium}
  - {id: r24, type: medium}
  - {id: r25, type: medium}
  - {id: r26, type: medium}
  - {id: r27, type: medium}
  - {id: r28, type: medium}
  - {id: r29, type: medium}
  - {id: r30, type: medium}
  - {id: r31, type: medium}
  - {id: r32, type: medium}
  - {id: r33, type: medium}
  - {id: r34, type: large}
  - {id: r35, type: large}
  - {id: r36, type: large}
  - {id: r37, type: large}
  - {id: r38, type: large}
  - {id: r39, type: large}
  - {id: r40, type: large}
tasks:
  - id: push_box
    value: 55
    requires: {bumper.force: 55}
    robot_requires: {laser: 1, comm: 1}
allocation: {method: vig-adams, params: {k: 15, window: 0.05, balance: false, cost_unused: 1, class_reduction: true}}
expect:
  # Fig. 4(a): the coalition the paper reports.
  - {task: push_box, robots: [r1, r34, r35]}
  - {task: push_box, score: 55}
  - {stats: {balance.push_box: {approx: 0.507137, tol: 1.0e-6}}}
  # Section IV-D: 3 classes capped at 15/13/7 give 691 stage-1 multisets
  # instead of the 84,585,398,827 subsets of at most 15 of 40 robots.
  - {stats: {generated: 691}}
