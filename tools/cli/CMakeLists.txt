# coalesce::cli: input loading (strict YAML with file:line:col), the
# subcommands and benchmarks behind the `coalesce` executable.
add_library(coalesce_cli STATIC
  yaml_reader.cc
  scenario_loader.cc
  run_expectations.cc
  world_loader.cc
  problem_loader.cc
  expectations.cc
  app.cc
  cmd_run.cc
  overlay.cc
  cmd_allocate.cc
  bench_util.cc
  bench_sim.cc
  bench_allocation.cc
  bench_scenarios.cc
)
target_link_libraries(coalesce_cli PUBLIC coalesce_allocation coalesce_behaviors coalesce_sim yaml-cpp)
