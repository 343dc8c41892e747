# coalesce::cli: scenario and problem loading (over sim/'s YAML reader and
# world files), the subcommands and benchmarks behind the `coalesce` executable.
add_library(coalesce_cli STATIC
  scenario_loader.cc
  monitor_keys.cc
  run_expectations.cc
  problem_loader.cc
  expectations.cc
  params.cc
  overlay.cc
  run.cc
  run_output.cc
  reference.cc
  junit.cc
  cmd_list.cc
  app.cc
  method_params.cc
  cmd_run.cc
  overlay.cc
  cmd_allocate.cc
  bench_util.cc
  bench_sim.cc
  bench_allocation.cc
  bench_scenarios.cc
)
target_link_libraries(coalesce_cli PUBLIC coalesce_allocation coalesce_behaviors coalesce_sim)
# The run library of the installed package (run.h): coalesce::run.
add_library(coalesce::run ALIAS coalesce_cli)
add_library(coalesce::cli ALIAS coalesce_cli)

# `coalesce --version`: the project version and the commit it was configured
# from (reconfigure to refresh the commit; "unknown" outside a git checkout).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE COALESCE_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE commit_rc)
if(NOT commit_rc EQUAL 0 OR COALESCE_COMMIT STREQUAL "")
  set(COALESCE_COMMIT unknown)
endif()
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/tools/cli/version.h @ONLY)
target_include_directories(coalesce_cli PRIVATE ${PROJECT_BINARY_DIR}/generated)
