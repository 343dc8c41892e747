# A project of a Coalesce user, outside the Coalesce build: it finds the
# installed package, registers its own allocation method and controller
# (extensions.h), runs a scenario with them, and keeps its scenarios under
# CTest with the exported function, one of them against a committed
# reference run.
#   cmake -S tools/examples/custom_method -B /tmp/ex -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build /tmp/ex && /tmp/ex/custom_method scenarios/nearest.yaml && ctest --test-dir /tmp/ex
cmake_minimum_required(VERSION 3.22)
project(coalesce_custom_method LANGUAGES CXX)

find_package(coalesce 0.2 REQUIRED)

# A program that runs one scenario through the run library with "nearest".
add_executable(custom_method main.cc)
target_link_libraries(custom_method PRIVATE coalesce::run)
# The project's own command line: `coalesce` with "nearest" and "circle" known.
add_executable(my_coalesce my_coalesce.cc)
target_link_libraries(my_coalesce PRIVATE coalesce::cli)

enable_testing()
add_test(NAME custom_method.nearest
         COMMAND custom_method ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/nearest.yaml)
# The user's own scenarios as regression tests (example.nearest,
# example.circle), run by the project's command so its controller is known.
coalesce_add_scenario_tests(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/scenarios PREFIX example
                            COMMAND my_coalesce)
# The circle controller changed on purpose: the reference comparison must
# fail and print the first divergence (robot a, just after t = 1 s, when the
# change begins).
add_test(NAME example.circle_drifted
         COMMAND my_coalesce run ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/circle.yaml --quiet
                 --out ${CMAKE_BINARY_DIR}/drifted)
set_tests_properties(example.circle_drifted PROPERTIES ENVIRONMENT CUSTOM_METHOD_DRIFT=1
                     PASS_REGULAR_EXPRESSION "first divergence at t = 1\\.[0-9]+ s, body a, (x|y|heading):")
