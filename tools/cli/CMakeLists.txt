# coalesce::cli: the subcommands and benchmarks behind the `coalesce`
# executable: flags and printing over the run library (behaviors/live).
add_library(coalesce_cli STATIC
  cmd_list.cc
  app.cc
  cmd_run.cc
  cmd_allocate.cc
  bench_util.cc
  bench_sim.cc
  bench_allocation.cc
  bench_scenarios.cc
)
target_link_libraries(coalesce_cli PUBLIC coalesce_live)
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
