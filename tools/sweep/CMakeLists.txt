# coalesce::sweep: experiment files, the scenario generator, the local
# process pool, Slurm submission and collecting results (`coalesce sweep`).
add_library(coalesce_sweep STATIC
  util.cc
  stats.cc
  experiment.cc
  generator.cc
  plan.cc
  pool.cc
  collect.cc
  cmd_sweep.cc
)
target_link_libraries(coalesce_sweep PUBLIC coalesce_cli)
# Experiment files are rewritten and results read back with yaml-cpp directly.
target_link_libraries(coalesce_sweep PRIVATE yaml-cpp)
# The source tree: provenance's commit and `coalesce report`'s script.
target_compile_definitions(coalesce_sweep PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
