add_subdirectory(cli)
add_subdirectory(sweep)

# The `coalesce` command; everything it does lives in tools/cli and tools/sweep.
add_executable(coalesce main.cc)
target_link_libraries(coalesce PRIVATE coalesce_cli coalesce_sweep)

# `import coalesce`: the Python module (tools/python/README.md).
if(COALESCE_PYTHON)
  add_subdirectory(python)
endif()
