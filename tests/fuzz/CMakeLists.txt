# libFuzzer targets for the loaders (COALESCE_FUZZ=ON, clang only; see
# tools/fuzz). Every library is built with coverage instrumentation and
# AddressSanitizer (the top-level CMakeLists), the targets link libFuzzer.
#
# Each target links the library whose loader it drives: the world file is
# sim's; the problem and scenario files are read by the run library
# (behaviors/live), whose scenario loader checks task types, controllers and
# monitors against the behaviors' registries, so it links all of it (a
# hand-picked source list went stale when the loader grew).
add_executable(fuzz_world fuzz_world.cc)
target_link_libraries(fuzz_world PRIVATE coalesce_sim)
foreach(target fuzz_scenario fuzz_problem)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE coalesce_live)
endforeach()
# The experiment file is read by the sweep library (tools/sweep), which
# plans runs over the scenario loader.
add_executable(fuzz_experiment fuzz_experiment.cc)
target_link_libraries(fuzz_experiment PRIVATE coalesce_sweep)
foreach(target fuzz_world fuzz_scenario fuzz_problem fuzz_experiment)
  target_compile_definitions(${target} PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
