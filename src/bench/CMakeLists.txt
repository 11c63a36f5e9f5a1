# bench: the OMPL benchmark behind `ddp bench`, the paper's open-loop studies and the results
# document behind `ddp report`.
ompl_ddp_library(ompl_ddp_bench
  ompl_bench.cpp
  studies.cpp
  verdicts.cpp
  study_io.cpp
  results_document.cpp
  report.cpp
  snapshot_selection.cpp
)
target_link_libraries(ompl_ddp_bench PUBLIC ompl_ddp_planner ompl_ddp_sampling ompl_ddp_view PRIVATE ompl_ddp_util nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
