# GoogleTest suites mirroring the sources. One executable per area keeps the
# link count low on a two-core machine; CTest sees every test case.
include(GoogleTest)

function(coalesce_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

coalesce_test(cli_tests SOURCES cli/yaml_reader_test.cc LIBS coalesce_cli)
coalesce_test(sim_json_tests SOURCES sim/json_test.cc LIBS coalesce_sim)
coalesce_test(iq_asymtre_tests SOURCES allocation/iq_asymtre_test.cc LIBS coalesce_allocation)
