# Fuzz harnesses for every reader of outside input. Two builds use them:
#  - every build: replay_<name> runs the harness over fuzz/regressions/<name> and the seed
#    corpus fuzz/corpus/<name> (ctest label fuzz-replay), so found crashes stay fixed;
#  - OMPL_DDP_FUZZ=ON with clang: fuzz_<name> is a libFuzzer binary; ctest runs each for
#    OMPL_DDP_FUZZ_SECONDS (label fuzz).
set(OMPL_DDP_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzzer runs under ctest")
set(harnesses scene mesh octomap dataset pose)
set(scene_libs ompl_ddp_scene)
set(mesh_libs ompl_ddp_scene)
set(octomap_libs ompl_ddp_scene)
set(dataset_libs ompl_ddp_data)
set(pose_libs ompl_ddp_geometry)
# The checkpoint loader and the planner parameters: the libtorch stages, which the fuzz build
# (without OMPL_DDP_WITH_TORCH) builds for these two alone, instrumented like the rest.
if(OMPL_DDP_TORCH_STAGES)
  list(APPEND harnesses checkpoint params)
  set(checkpoint_libs ompl_ddp_model)
  set(params_libs ompl_ddp_planner)
endif()

foreach(h ${harnesses})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
  file(MAKE_DIRECTORY ${corpus} ${regressions})
  if(OMPL_DDP_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE ${${h}_libs})
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${h})
    file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    add_test(NAME fuzz_${h}
             COMMAND fuzz_${h} -max_total_time=${OMPL_DDP_FUZZ_SECONDS} -rss_limit_mb=2560 -max_len=2000000
                     -timeout=20 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${h}-
                     ${work} ${corpus} ${regressions})
    set_tests_properties(fuzz_${h} PROPERTIES LABELS fuzz TIMEOUT 600
                         ENVIRONMENT "OPENBLAS_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=1;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/scripts/lsan.supp")
  else()
    add_executable(replay_${h} fuzz_${h}.cpp replay_main.cpp)
    target_link_libraries(replay_${h} PRIVATE ${${h}_libs})
    ompl_ddp_warnings(replay_${h})
    add_test(NAME replay_${h} COMMAND replay_${h} ${corpus} ${regressions})
    set_tests_properties(replay_${h} PROPERTIES LABELS fuzz-replay ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
endforeach()
