# How do the methods scale with the team, in execution? Generated arenas
# (tools/sweep/README.md "Generated scenarios") from 10 to 500 robots, one
# task mix: a box push (two laser robots) per 10 robots and a navigation
# goal (a camera robot) per 20, half laser, 30 % camera and 20 % bumper
# robots, no obstacles (with posts, pushers of every method stalled at them:
# the local planner's limit, not the methods'). Each seed is its own layout.
# A method that does not finish a run within run_timeout is a `timeout` row:
# "all methods that finish" is read from the table, not chosen beforehand.
#
#   coalesce sweep scenarios/experiments/scaling_generated.yaml --out OUT
#   coalesce report OUT
# Committed results: tools/bench/results/sweeps/scaling_generated/
name: scaling_generated
description: all methods on generated arenas of 10 to 500 robots, one task mix
scenarios:
  # The largest teams first, with one seed (a 500-robot run takes minutes of
  # wall time here): if the sweep is cut short, what is missing is the third
  # seed of a small size, not a size.
  - name: gen
    seeds: [1]
    generate:
      robots: [200, 500]
      mix: {laser: 0.5, camera: 0.3, bumper: 0.2}
      box_push_per_robot: 0.1
      navigate_per_robot: 0.05
      obstacle_density: 0
  - name: gen
    generate:
      robots: [10, 20, 50, 100]
      mix: {laser: 0.5, camera: 0.3, bumper: 0.2}
      box_push_per_robot: 0.1
      navigate_per_robot: 0.05
      obstacle_density: 0
methods: all
seeds: {first: 1, count: 3}
duration: 90
run_timeout: 120
measures: [success, completion_time, makespan, distance, allocation_time, messages, round_optimum]
