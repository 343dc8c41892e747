# Vig and Adams, "Multi-Robot Coalition Formation", IEEE T-RO 2006,
# section V-B, Table I ("Coalition formation results for real box-pushing
# tasks"), reading 4: three Pioneer 3-DX robots, two box-pushing tasks,
# maximum coalition size k = 2.
#
# The paper's mapping, used as is: every 0.05 m/s of a robot's speed is ten
# capability units, every pound in the box is ten units of task value, and a
# coalition can push a box when its summed capability covers the task value.
# So each task requires `capability` equal to its value (one dimension, sum),
# and one unit of over-supplied capability costs one value unit (cost_unused:
# 1, the identity evaluation function of section III-A).
#
# Parameters needed to reproduce Table I (what the paper does not state):
# - window: 0.3. With the 5% window of section IV-C the BC cannot act in
#   readings 1-3: the task-1 coalition the paper forms "with BC" has a value
#   20% (readings 1-2) or 28.6% (reading 3) below the best value, outside
#   any window narrower than 2/7. The paper mentions "minor algorithm
#   adjustments" for the real robots without detail; 0.3 is the round
#   window that reproduces all nine readings (checked below with 0.05, too).
# - "With BC" is balance: true (stage 2 step 3: rank the window by eq. 3);
#   "without BC" is balance: false (rank by value, Shehory-Kraus). The FTC of
#   section V-A gives the same coalitions here, since every feasible
#   coalition has two members (checked below).
# - Ties (equal value and BC) go to the smaller coalition, then the lower
#   robot numbers: {1,3} rather than {2,3} in readings 1-2.
#
# Readings 4-6: no pair covers either task; three robots would (in reading
# 4 and 6), but k = 2. No coalition forms with or without the BC.
name: vig_adams_table1_reading4
resources:
  capability: {combine: sum}
robots:
  - {id: robot1, resources: {capability: 25}}
  - {id: robot2, resources: {capability: 20}}
  - {id: robot3, resources: {capability: 20}}
tasks:
  - {id: task1, value: 50, requires: {capability: 50}}
  - {id: task2, value: 70, requires: {capability: 70}}
allocation: {method: vig-adams, params: {k: 2, window: 0.3, balance: true, cost_unused: 1}}
expect:
  # Table I reading 4: no coalition with or without the BC ("-").
  - {task: task1, unassigned: true}
  - {task: task2, unassigned: true}
  - {params: {k: 2, window: 0.3, balance: false, cost_unused: 1}, task: task1, unassigned: true}
  - {params: {k: 2, window: 0.3, balance: false, cost_unused: 1}, task: task2, unassigned: true}
