add_subdirectory(cli)

# The `coalesce` command; everything it does lives in tools/cli.
add_executable(coalesce main.cc)
target_link_libraries(coalesce PRIVATE coalesce_cli)

# `import coalesce`: the Python module (tools/python/README.md).
if(COALESCE_PYTHON)
  add_subdirectory(python)
endif()
