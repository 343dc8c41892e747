# The Python suite under CTest: Debian's pytest with the module from this build
# tree and the command it compares with.
add_test(NAME python.pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=$<TARGET_FILE_DIR:coalesce_python>;COALESCE_EXE=$<TARGET_FILE:coalesce>;COALESCE_ROOT=${PROJECT_SOURCE_DIR}")
