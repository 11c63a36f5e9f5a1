# The bench stage: the paper's studies on the tiny models, the verdict rules, the report (also
# from an installed tree).
ompl_ddp_torch_test(test_bench SOURCES test_studies.cpp test_verdicts.cpp test_report.cpp test_snapshot_selection.cpp
                    test_install.cpp LABELS bench)
target_compile_definitions(test_bench PRIVATE DDP_EXE="$<TARGET_FILE:ddp>" CMAKE_EXE="${CMAKE_COMMAND}")
add_dependencies(test_bench ddp)
find_package(PNG REQUIRED)
target_link_libraries(test_bench PRIVATE PNG::PNG)
