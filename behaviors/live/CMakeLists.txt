# coalesce::run (coalesce_live): the run library. A scenario file read once
# (scenario_file: run settings, tasks, expectations, monitors; the world
# through sim/world_file, the allocation keys through problem_loader), a Run
# that steps it (run.h), and its observers: recording, snapshots and video
# (run_output), reference comparison (reference), JUnit (junit). The CLI,
# the sweep, the benches, the Python module and the tests all drive this
# one Run. Engine-neutral: it builds worlds through sim/world_factory.h and
# never includes an engine header.
add_library(coalesce_live STATIC
  scenario_file.cc
  task_roles_check.cc
  monitor_keys.cc
  run_expectations.cc
  problem_loader.cc
  expectations.cc
  params.cc
  method_params.cc
  overlay.cc
  run.cc
  run_output.cc
  reference.cc
  junit.cc
)
target_link_libraries(coalesce_live PUBLIC coalesce_behaviors coalesce_allocation coalesce_sim)
add_library(coalesce::run ALIAS coalesce_live)
