# libFuzzer targets for the loaders (COALESCE_FUZZ=ON, clang only; see
# tools/fuzz). Every library is built with coverage instrumentation and
# AddressSanitizer (the top-level CMakeLists), the targets link libFuzzer.
foreach(target fuzz_world fuzz_scenario fuzz_problem)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE coalesce_cli)
  target_compile_definitions(${target} PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
