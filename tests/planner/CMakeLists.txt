# The OMPL stage: DdpPlanner, validity checking, diffusion samplers, seeded planners, and the
# `ddp bench` logs read by OMPL's ompl_benchmark_statistics. Uses the tiny models of the
# make_tiny_models fixture (tests/model).
add_executable(test_planner
  planner_fixture.cpp
  test_scene_validity.cpp
  test_ddp_planner.cpp
  test_state_samplers.cpp
  test_seeded_planners.cpp
  test_ompl_bench.cpp
  test_thread_safety.cpp
  test_any_scene.cpp
)
target_link_libraries(test_planner PRIVATE ompl_ddp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_planner PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           OMPL_DDP_BINARY_DIR="${PROJECT_BINARY_DIR}" DDP_EXE="$<TARGET_FILE:ddp>"
                           OMPL_BENCHMARK_STATISTICS="/usr/bin/ompl_benchmark_statistics" PYTHON3="/usr/bin/python3")
add_dependencies(test_planner ddp)
ompl_ddp_warnings(test_planner)
ompl_ddp_discover_tests(test_planner LABEL planner TIMING DdpPlanner.ATenMillisecondTerminationConditionStopsItOnTime
                               BITstar.PlansInSE3WithAnObjectiveWhoseSamplerGivesUp
                        PROPERTIES FIXTURES_REQUIRED tiny_models ENVIRONMENT OPENBLAS_NUM_THREADS=1)
