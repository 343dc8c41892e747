# A project of a Coalesce user, outside the Coalesce build: it finds the
# installed package, registers its own allocation method, runs a scenario
# with it and keeps two scenarios under CTest with the exported function.
#   cmake -S tools/examples/custom_method -B /tmp/ex -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build /tmp/ex && /tmp/ex/custom_method scenarios/nearest.yaml && ctest --test-dir /tmp/ex
cmake_minimum_required(VERSION 3.22)
project(coalesce_custom_method LANGUAGES CXX)

find_package(coalesce 0.2 REQUIRED)

add_executable(custom_method main.cc)
target_link_libraries(custom_method PRIVATE coalesce::run)

enable_testing()
add_test(NAME custom_method.nearest
         COMMAND custom_method ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/nearest.yaml)
# The user's own scenarios as regression tests, run by the installed command.
coalesce_add_scenario_tests(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/scenarios PREFIX example)
