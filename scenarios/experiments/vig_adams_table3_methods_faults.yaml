# Which coalition method does best in execution on Vig and Adams' multi-task
# arena (Table III reading 1: 40 robots; 4 box pushes, a foraging task and
# two sentry duties at once, scenarios/papers/vig_adams_table3_reading1_run.yaml),
# and how much do drive faults cost each of them?
#
# Every method runs the same live loop on the same 30 seeds, once without
# faults and once with each team robot's drive stopping with probability
# 0.1 at a time uniform in [3 s, 20 s] (the same robots and instants for
# every method of a seed). The scenario's own expectations name vig-adams'
# coalitions, so the other methods' runs exit 1: the table reads the tasks'
# outcomes, not the exit codes.
#
#   coalesce sweep scenarios/experiments/vig_adams_table3_methods_faults.yaml --out OUT
#   coalesce report OUT
# Committed results: tools/bench/results/sweeps/vig_adams_table3_methods_faults/
name: vig_adams_table3_methods_faults
description: all methods on Vig and Adams' Table III arena, 30 seeds, without and with drive faults
scenarios:
  - {file: ../papers/vig_adams_table3_reading1_run.yaml, name: table3_reading1}
methods: all
seeds: {first: 1, count: 30}
faults:
  - none
  - {name: drive_p0.1, drive: {p: 0.1, window: [3, 20]}}
run_timeout: 300
measures: [success, completion_time, makespan, distance, value, allocation_time]
