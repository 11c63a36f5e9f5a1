# run: the planners on the simulated robot. The DDP strategies and OMPL's planners as executor
# callbacks, the closed-loop run, the paper's experiment in simulation and its tables
# (`ddp run`, `ddp experiment`). It links the planner stage and the simulator, so that
# ompl_ddp_sim stays free of libtorch and OMPL.
ompl_ddp_library(ompl_ddp_run
  run_planners.cpp
  closed_loop.cpp
  experiment.cpp
  experiment_tables.cpp
  arm_frames.cpp
)
target_link_libraries(ompl_ddp_run PUBLIC ompl_ddp_planner ompl_ddp_sampling ompl_ddp_sim ompl_ddp_view
                      PRIVATE ompl_ddp_util nlohmann_json::nlohmann_json)
