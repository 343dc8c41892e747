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

coalesce_test(cli_tests SOURCES cli/yaml_reader_test.cc cli/problem_loader_test.cc cli/method_params_test.cc
  LIBS coalesce_cli)
coalesce_test(sim_json_tests SOURCES sim/json_test.cc LIBS coalesce_sim)

# Every scenario is a regression test with its own pass criteria (`expect:`),
# without a line of C++: files with a world run in physics (`coalesce run`),
# allocation-only files through `coalesce allocate`; both exit 1 when a
# criterion fails. The same function is exported for users' projects.
include(${PROJECT_SOURCE_DIR}/tools/package/CoalesceScenarioTests.cmake)
coalesce_add_scenario_tests(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios COMMAND coalesce
                            WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
coalesce_add_scenario_tests(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/papers COMMAND coalesce
                            WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Parity: every physics scenario again on MuJoCo, against the same expect:
# (tools/engine-parity tabulates both engines; tools/bench/results/engines.txt).
foreach(dir scenarios scenarios/papers)
  coalesce_add_scenario_tests(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir} PREFIX scenario_mujoco PHYSICS_ONLY
                              COMMAND coalesce ARGS --engine mujoco WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Physics paper scenarios whose expect: also holds the papers' allocations
# (coalitions, leaders, scores at the start poses): `coalesce allocate` checks those.
foreach(name chen2011_section5_run ren2021_table1_run)
  add_test(NAME scenario.${name}.allocation
           COMMAND coalesce allocate ${PROJECT_SOURCE_DIR}/scenarios/papers/${name}.yaml)
endforeach()
# One task, every method (issue 9): scenarios no paper has, with tasks
# declared by type and numbers only, run under each registered method and
# judged by the same expect: (what happened in the world).
# tools/methods-matrix tabulates every physics scenario this way.
set(COALESCE_METHODS leader-follower exhaustive-15 vig-adams hierarchical iq-asymtre optimal optimal-ilp)
foreach(name warehouse_mixed convoy_find_entity fault_line_leader)
  foreach(method ${COALESCE_METHODS})
    add_test(NAME scenario_methods.${name}.${method}
             COMMAND coalesce run ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml --method ${method} --quiet
                     --no-video --out ${CMAKE_BINARY_DIR}/scenario_methods-out/${name}-${method}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
endforeach()
# The 30-robot team: every method (optimal's branch and bound over classes
# of interchangeable robots answers it in milliseconds).
foreach(method ${COALESCE_METHODS})
  add_test(NAME scenario_methods.warehouse_30.${method}
           COMMAND coalesce run ${PROJECT_SOURCE_DIR}/scenarios/warehouse_30.yaml --method ${method} --quiet
                   --no-video --out ${CMAKE_BINARY_DIR}/scenario_methods-out/warehouse_30-${method}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Seeds on which a behavior failed in a sweep over fresh seeds (tools/sweep-seeds),
# as regression tests of what happened in the world (each file's expect:):
# - warehouse_30 185, 189 (vig-adams, its own method), where the red foragers
#   s2 and s3 delivered 1 of 2 pucks (session 11's sweep over seeds 185-192,
#   tools/bench/results/seeds_s11_185.txt): on 185 s3 stood beside the point
#   behind red1 until it counted itself wedged, and s2 gave red1 up while
#   turning to face it; on 189 red2 slid off s2's bumper out of its camera's
#   view and the search never came back to it (behaviors/forage.h);
# - vig_adams_ftc40_c_run 10, 13, where the box did not move in 43 s: the
#   outermost pushers (2 m from the box's centre) went back from align to
#   approach on every noisy gps fix and were never ready (behaviors/box_push.cc,
#   kAlign);
# - zhang_parker_fig4_line_9 13, where F3 ended 0.54 m from its place: the
#   line's direction came from the leader's first gps fix 4 m from the goal,
#   turning the line by 2 degrees (behaviors/navigate.cc, LineOrigin);
# - vig_adams_table3_reading1_run 36, where forage1 reported 3 deliveries with
#   2 pucks in place: r18, going for a puck beside the goal, took up the one
#   r16 had delivered there and delivered it again (behaviors/forage.cc,
#   TakenElsewhere).
foreach(case warehouse_30:185 warehouse_30:189 papers/vig_adams_ftc40_c_run:10
             papers/vig_adams_ftc40_c_run:13 papers/zhang_parker_fig4_line_9:13
             papers/vig_adams_table3_reading1_run:36)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 seed)
  get_filename_component(name ${file} NAME)
  add_test(NAME scenario_seeds.${name}.${seed}
           COMMAND coalesce run ${PROJECT_SOURCE_DIR}/scenarios/${file}.yaml --seed ${seed} --quiet
                   --no-video --out ${CMAKE_BINARY_DIR}/scenario_seeds-out/${name}-${seed}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Papers' pushes under a method the papers' files do not name: IQ-ASyMTRe
# reads Table II's two laser slots as two pushers and the ftc40 push's summed
# bumper.force 55 as three at least (behaviors/live/task_roles_check.cc), and
# its ties among equal-cost executors go to the nearest (Table III's team of
# one type). Their expect: minus the file method's allocation criteria holds.
foreach(name vig_adams_table2_reading1_run vig_adams_table3_reading1_run vig_adams_ftc40_a_run)
  add_test(NAME scenario_methods.${name}.iq-asymtre
           COMMAND coalesce run ${PROJECT_SOURCE_DIR}/scenarios/papers/${name}.yaml --method iq-asymtre --quiet
                   --no-video --out ${CMAKE_BINARY_DIR}/scenario_methods-out/${name}-iq-asymtre
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
coalesce_test(sim_world_tests
  SOURCES sim/box2d_world_test.cc sim/determinism_test.cc sim/validate_test.cc
  LIBS coalesce_sim)
coalesce_test(sim_mujoco_tests SOURCES sim/mujoco_world_test.cc LIBS coalesce_sim)
coalesce_test(cli_world_tests SOURCES cli/world_loader_test.cc LIBS coalesce_cli)
target_compile_definitions(cli_world_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
coalesce_test(sim_render_tests SOURCES sim/render_test.cc sim/mujoco_render_test.cc sim/rendered_camera_test.cc LIBS coalesce_sim)
coalesce_test(sim_recorder_tests SOURCES sim/recorder_test.cc LIBS coalesce_sim)
coalesce_test(cli_run_tests SOURCES cli/run_test.cc cli/run_api_test.cc cli/onboard_test.cc LIBS coalesce_cli)
# Regression in users' projects: registries, reference runs, JUnit reports.
coalesce_test(cli_regress_tests SOURCES cli/regress_test.cc LIBS coalesce_cli)
add_test(NAME cli.junit_xml COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/cli/junit_test.py
         $<TARGET_FILE:coalesce>)
# The generated large scenario (tools/gen-scale-scenario) at 200 robots: it
# loads, runs in physics with live allocation rounds and is reported
# (tools/bench-scale-scenario); its 10,000-robot version is a benchmark, not a test.
add_test(NAME scale_scenario_smoke COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/bench-scale-scenario
         --robots 200 --seconds 20 --binary $<TARGET_FILE:coalesce> --out ${CMAKE_BINARY_DIR}/scale-smoke)
set_tests_properties(scale_scenario_smoke PROPERTIES PASS_REGULAR_EXPRESSION "allocation rounds: [1-9]")
coalesce_test(cli_bench_scenarios_tests SOURCES cli/bench_scenarios_test.cc LIBS coalesce_cli)
target_compile_definitions(cli_run_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
coalesce_test(cli_bad_input_tests SOURCES cli/bad_input_test.cc LIBS coalesce_cli)
target_compile_definitions(cli_bad_input_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
coalesce_test(sim_sensor_tests SOURCES sim/sensors_test.cc sim/spatial_index_test.cc sim/rng_test.cc LIBS coalesce_sim)
coalesce_test(behaviors_tests SOURCES behaviors/wander_test.cc behaviors/task_manager_test.cc behaviors/grid_planner_test.cc
  behaviors/jam_monitor_test.cc LIBS coalesce_live)
coalesce_test(allocation_tests
  SOURCES allocation/model_test.cc allocation/requirements_test.cc allocation/visibility_test.cc
          allocation/problem_file_test.cc
          allocation/optimal_test.cc allocation/optimal_ilp_test.cc allocation/contract_test.cc
          allocation/task_views_test.cc
          allocation/task_views_methods_test.cc
  LIBS coalesce_allocation)
coalesce_test(allocation_cli_tests SOURCES allocation/registry_test.cc LIBS coalesce_cli)
coalesce_test(behaviors_task_tests
  SOURCES behaviors/box_push_test.cc behaviors/forage_test.cc behaviors/sentry_test.cc
          behaviors/task_judge_test.cc
  LIBS coalesce_live)
coalesce_test(leader_follower_tests SOURCES allocation/leader_follower_test.cc LIBS coalesce_allocation yaml-cpp)
coalesce_test(leader_follower_file_tests SOURCES allocation/leader_follower_file_test.cc LIBS coalesce_cli)
coalesce_test(vig_adams_tests SOURCES allocation/vig_adams_test.cc LIBS coalesce_allocation)
coalesce_test(vig_adams_scenario_tests SOURCES allocation/vig_adams_scenarios_test.cc LIBS coalesce_cli)
coalesce_test(hierarchical_tests SOURCES allocation/hierarchical_test.cc LIBS coalesce_allocation)
coalesce_test(hierarchical_file_tests SOURCES allocation/hierarchical_file_test.cc LIBS coalesce_cli)
coalesce_test(iq_asymtre_tests SOURCES allocation/iq_asymtre_test.cc LIBS coalesce_allocation)
coalesce_test(iq_asymtre_files_tests SOURCES allocation/iq_asymtre_files_test.cc LIBS coalesce_cli)
target_compile_definitions(iq_asymtre_files_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
coalesce_test(behaviors_nav_tests SOURCES behaviors/navigate_test.cc behaviors/find_entity_test.cc
  behaviors/jam_live_test.cc LIBS coalesce_live)
coalesce_test(behaviors_localization_filter_tests SOURCES behaviors/localization_filter_test.cc
  LIBS coalesce_behaviors)
coalesce_test(behaviors_fault_tests SOURCES behaviors/faults_test.cc LIBS coalesce_live)
coalesce_test(cli_faults_tests SOURCES cli/faults_run_test.cc LIBS coalesce_cli)
coalesce_test(cli_box_push_roles_tests SOURCES cli/box_push_roles_test.cc LIBS coalesce_cli)
target_compile_definitions(cli_box_push_roles_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(cli_faults_tests PRIVATE COALESCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The live loop's visibility, channels and plans (IQ-ASyMTRe in physics).
coalesce_test(sim_line_of_sight_tests SOURCES sim/line_of_sight_test.cc LIBS coalesce_sim)
coalesce_test(behaviors_live_tests SOURCES behaviors/live_loop_test.cc LIBS coalesce_live)
# A user task type with its own judge, through the live loop.
coalesce_test(behaviors_user_task_tests SOURCES behaviors/user_task_type_test.cc LIBS coalesce_live)
# coalesce sweep: experiment files, the generator, statistics and sweeps
# compared with single runs (they exec the built `coalesce`).
coalesce_test(sweep_tests SOURCES sweep/sweep_test.cc LIBS coalesce_sweep)
target_compile_definitions(sweep_tests PRIVATE COALESCE_EXE="$<TARGET_FILE:coalesce>")
add_dependencies(sweep_tests coalesce)
# Under ASan/UBSan the six-method sweep test checks memory errors, not
# breadth: 3 seeds instead of 20 (it took ~350 s of the CI budget).
if(COALESCE_SANITIZE)
  target_compile_definitions(sweep_tests PRIVATE COALESCE_SWEEP_TEST_SEEDS=3)
endif()
# The plots of a small sweep, checked as pictures (Debian's python3 has
# python3-matplotlib; a pyenv or venv python3 on PATH may not).
add_test(NAME report.plots COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/report/report_test.py $<TARGET_FILE:coalesce>)
# A real one-node Slurm cluster, started and stopped by the test
# (tools/install-deps installs Slurm and MUNGE); CI runs it like any test.
add_test(NAME sweep.slurm COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/sweep/slurm_test.py
         $<TARGET_FILE:coalesce> ${PROJECT_SOURCE_DIR})
set_tests_properties(report.plots sweep.slurm PROPERTIES LABELS "sweep" TIMEOUT 600)
set_tests_properties(sweep.slurm PROPERTIES LABELS "sweep;slurm" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
