# The closed loop (label run): the planners as executor callbacks, `ddp run` and the
# experiment table. Classic planners on scn1 and the tiny diffusion models of the
# make_tiny_models fixture (tests/model); short simulated time limits keep each test to seconds.
find_package(PNG REQUIRED)
add_executable(test_run test_run_planners.cpp test_closed_loop.cpp test_experiment.cpp test_cli_run.cpp test_real_scenes.cpp test_viewer.cpp)
target_link_libraries(test_run PRIVATE ompl_ddp_run ompl_ddp_sim nlohmann_json::nlohmann_json PNG::PNG GTest::gtest GTest::gtest_main)
target_compile_definitions(test_run PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           OMPL_DDP_BINARY_DIR="${PROJECT_BINARY_DIR}" DDP_EXE="$<TARGET_FILE:ddp>"
                           PLOT_RUNS_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_runs.py" PYTHON3="/usr/bin/python3")
add_dependencies(test_run ddp)
ompl_ddp_warnings(test_run)
ompl_ddp_discover_tests(test_run LABEL run TIMING ClosedLoopTiming.WithPlanningFasterThanRealTime
                        PROPERTIES FIXTURES_REQUIRED tiny_models ENVIRONMENT OPENBLAS_NUM_THREADS=1)
