# view: the self-contained 3-D page of a scene with plans, benchmark paths, study cells and runs
# (`ddp view`, `ddp report`, `ddp experiment`). three.js is read at run time from libjs-three.
ompl_ddp_library(ompl_ddp_view
  viewer.cpp
)
target_link_libraries(ompl_ddp_view PUBLIC ompl_ddp_scene ompl_ddp_geometry nlohmann_json::nlohmann_json PRIVATE ompl_ddp_util)
