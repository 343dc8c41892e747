# The Python module `coalesce` (pybind11): the run library, allocation and the
# method registry from Python. From the build tree: PYTHONPATH=build/tools/python.
pybind11_add_module(coalesce_python MODULE coalesce_module.cc convert.cc)
# The test suite's C++ twin of its Python greedy method lives in the module
# itself: a second extension module would link its own copy of the static
# libraries and so its own allocation::Registry, which the run never sees.
if(BUILD_TESTING)
  target_sources(coalesce_python PRIVATE tests/greedy_method.cc)
  target_compile_definitions(coalesce_python PRIVATE COALESCE_PYTHON_TESTING=1)
endif()
set_target_properties(coalesce_python PROPERTIES OUTPUT_NAME coalesce
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(coalesce_python PRIVATE coalesce_cli)

# Where the module goes under the install prefix: the directory the
# interpreter searches for that prefix. Debian's python3 reads
# /usr/lib/python3/dist-packages for /usr and lib/pythonX.Y/dist-packages for
# any other prefix (/usr/local); other builds of Python use site-packages.
if(NOT DEFINED COALESCE_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sys, sysconfig; v='%d.%d' % sys.version_info[:2]; deb='deb_system' in sysconfig.get_scheme_names(); p=sys.argv[1]; print(('lib/python3/dist-packages' if p == '/usr' else 'lib/python' + v + '/dist-packages') if deb else 'lib/python' + v + '/site-packages')"
      ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE py_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(COALESCE_PYTHON_INSTALL_DIR ${py_dir} CACHE STRING
      "Install directory of the Python module, relative to the install prefix")
endif()
install(TARGETS coalesce_python LIBRARY DESTINATION ${COALESCE_PYTHON_INSTALL_DIR})
# The suite is registered by tools/python/tests/CMakeLists.txt, from the top
# level after enable_testing().
