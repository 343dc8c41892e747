# The Python suite under CTest: Debian's pytest with the module from this build
# tree and the command it compares with.
add_test(NAME python.pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=$<TARGET_FILE_DIR:coalesce_python>;COALESCE_EXE=$<TARGET_FILE:coalesce>;COALESCE_ROOT=${PROJECT_SOURCE_DIR}")
# A sanitized module loaded into an unsanitized interpreter aborts unless the
# sanitizer runtimes come first in the process, so they are preloaded. The
# interpreter's own allocations are never freed at exit by design, so leak
# checking is off for this test only; every other check stays on.
if(COALESCE_SANITIZE)
  set(runtimes "")
  foreach(lib libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib}
                    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND runtimes ${path})
  endforeach()
  list(JOIN runtimes ":" preload)
  set_property(TEST python.pytest APPEND PROPERTY ENVIRONMENT
               "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
