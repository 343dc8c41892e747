# libFuzzer targets for the loaders (COALESCE_FUZZ=ON, clang only; see
# tools/fuzz). Every library is built with coverage instrumentation and
# AddressSanitizer (the top-level CMakeLists), the targets link libFuzzer.
#
# The targets need the loaders, allocation, the physics and the sensors, not
# the live loop, the renderer or the subcommands: they link those sources
# alone, which keeps an instrumented build on a two-core machine to about
# half of coalesce_cli's. The loaders' one reference into behaviors/
# (TaskStateName, for printing a run's measured criteria) is never reached
# while loading; it is bound to abort(), so that reaching it is a finding,
# instead of building the live loop.
set(sim ${PROJECT_SOURCE_DIR}/sim)
add_library(coalesce_fuzz_loaders STATIC
  ${sim}/validate.cc ${sim}/overlap.cc ${sim}/box2d_world.cc ${sim}/rng.cc
  ${sim}/spatial_index.cc ${sim}/line_of_sight.cc ${sim}/sensor_readings.cc ${sim}/sensors.cc
  ${sim}/sensor_scene.cc ${sim}/json.cc ${sim}/json_value.cc ${sim}/yaml_file.cc ${sim}/world_file.cc
  ${PROJECT_SOURCE_DIR}/behaviors/live/scenario_file.cc
  ${PROJECT_SOURCE_DIR}/behaviors/live/problem_loader.cc
  ${PROJECT_SOURCE_DIR}/behaviors/live/run_expectations.cc
  ${PROJECT_SOURCE_DIR}/behaviors/live/expectations.cc
)
target_link_libraries(coalesce_fuzz_loaders PUBLIC coalesce_allocation box2d::box2d Eigen3::Eigen
                      yaml-cpp)
foreach(target fuzz_world fuzz_scenario fuzz_problem)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE coalesce_fuzz_loaders)
  target_compile_definitions(${target} PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer
                      -Wl,--defsym=_ZN8coalesce9behaviors13TaskStateNameENS0_9TaskStateE=abort)
endforeach()
