# Tests by stage, one executable per stage, registered with ctest through gtest_discover_tests.
find_package(GTest REQUIRED)
include(GoogleTest)

set(OMPL_DDP_SOURCE_DIR ${PROJECT_SOURCE_DIR})

# Registers the gtest cases of TARGET with ctest under LABEL. The cases named in TIMING assert
# on wall-clock time; they also get the label `timing`, so that a loaded machine can run the
# rest alone (ctest -LE timing). PROPERTIES are passed on to every case.
function(ompl_ddp_discover_tests target)
  cmake_parse_arguments(D "" "LABEL" "TIMING;PROPERTIES" ${ARGN})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${D_LABEL} ${D_PROPERTIES})
  if(D_TIMING)
    # Read by ctest after the discovered tests, whose names gtest_discover_tests leaves in
    # ${target}_TESTS (a case not built yet is skipped).
    set(script "")
    foreach(t ${D_TIMING})
      string(APPEND script "list(FIND ${target}_TESTS [=[${t}]=] at)\n"
                           "if(NOT at EQUAL -1)\n"
                           "  set_tests_properties([=[${t}]=] PROPERTIES LABELS \"${D_LABEL};timing\")\n"
                           "endif()\n")
    endforeach()
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${target}_timing_labels.cmake "${script}")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/${target}_timing_labels.cmake)
  endif()
endfunction()

function(ompl_ddp_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;TIMING" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             OMPL_DDP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ompl_ddp_warnings(${name})
  ompl_ddp_discover_tests(${name} LABEL ${T_LABELS} TIMING ${T_TIMING})
endfunction()

ompl_ddp_test(test_geometry SOURCES geometry/test_pose.cpp geometry/test_path.cpp LIBS ompl_ddp_geometry LABELS core)
ompl_ddp_test(test_scene SOURCES scene/test_scene.cpp scene/test_world.cpp scene/test_reward.cpp scene/test_shortest_path.cpp
              scene/test_obstacle_files.cpp scene/test_distance_grid.cpp scene/test_random_scenes.cpp LIBS ompl_ddp_scene ${OCTOMAP_LIBRARIES} LABELS core)
ompl_ddp_test(test_util SOURCES util/test_util.cpp util/test_package_data.cpp LIBS ompl_ddp_util LABELS core)
ompl_ddp_test(test_data SOURCES data/test_npz.cpp data/test_dataset.cpp LIBS ompl_ddp_data LABELS core)
ompl_ddp_test(test_cli_core SOURCES cli/test_cli_generate.cpp LIBS ompl_ddp_core LABELS core)
target_compile_definitions(test_cli_core PRIVATE DDP_EXE="$<TARGET_FILE:ddp>")
add_dependencies(test_cli_core ddp)

# The libtorch stages, the planner and bench stages; the simulator; the planners on the
# simulated robot. A stage that is built has its tests.
if(OMPL_DDP_WITH_TORCH)
  add_subdirectory(model)
  add_subdirectory(planner)
  add_subdirectory(bench)
endif()
if(OMPL_DDP_WITH_SIM)
  add_subdirectory(sim)
endif()
if(OMPL_DDP_WITH_TORCH AND OMPL_DDP_WITH_SIM)
  add_subdirectory(run)
endif()
