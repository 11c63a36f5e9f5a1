# Stages that need libtorch: the model and the sampler. Tiny networks, small data: the tiny
# models are trained once per run by the make_tiny_models fixture.
add_executable(make_tiny_models ../support/make_tiny_models.cpp)
target_link_libraries(make_tiny_models PRIVATE ompl_ddp)
target_compile_definitions(make_tiny_models PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           OMPL_DDP_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_test(NAME make_tiny_models COMMAND make_tiny_models)
set_tests_properties(make_tiny_models PROPERTIES FIXTURES_SETUP tiny_models LABELS model)

function(ompl_ddp_torch_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LABELS;TIMING" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ompl_ddp ${TORCH_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             OMPL_DDP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ompl_ddp_warnings(${name})
  ompl_ddp_discover_tests(${name} LABEL ${T_LABELS} TIMING ${T_TIMING}
                          PROPERTIES FIXTURES_REQUIRED tiny_models ENVIRONMENT OPENBLAS_NUM_THREADS=1)
endfunction()

ompl_ddp_torch_test(test_model SOURCES test_schedule.cpp test_network.cpp test_checkpoint.cpp test_trainer.cpp test_compute.cpp
                    test_general_model.cpp
                    LABELS model)
ompl_ddp_torch_test(test_sampling SOURCES ../sampling/test_cost.cpp ../sampling/test_sampler.cpp ../sampling/test_evaluate.cpp
                    ../sampling/test_quality.cpp
                    LABELS sampling)

ompl_ddp_torch_test(test_kill_resume SOURCES test_kill_resume.cpp LABELS model
                    TIMING KillResume.SigkillAtRandomMomentsLosesNothingButRecomputableSteps)
target_compile_definitions(test_kill_resume PRIVATE DDP_EXE="$<TARGET_FILE:ddp>")
add_dependencies(test_kill_resume ddp)

ompl_ddp_torch_test(test_cli_model SOURCES ../cli/test_cli_plan.cpp LABELS sampling)
target_compile_definitions(test_cli_model PRIVATE DDP_EXE="$<TARGET_FILE:ddp>")
add_dependencies(test_cli_model ddp)
