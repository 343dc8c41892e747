add_subdirectory(cli)
add_subdirectory(sweep)

# The `coalesce` command; flags and printing in tools/cli and tools/sweep over the run library (behaviors/live).
add_executable(coalesce main.cc)
target_link_libraries(coalesce PRIVATE coalesce_cli coalesce_sweep)

# `import coalesce`: the Python module (tools/python/README.md).
if(COALESCE_PYTHON)
  add_subdirectory(python)
endif()
