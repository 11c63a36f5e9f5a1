# planner: the OMPL stage. DdpPlanner, the diffusion state samplers and seeded planners, the
# scene's validity checker and motion validator, planner parameter files. None of these files
# includes libtorch: they use the sampler's plain C++ API.
ompl_ddp_library(ompl_ddp_planner
  state_space.cpp
  scene_validity.cpp
  diffusion_batch_cache.cpp
  ddp_planner.cpp
  state_samplers.cpp
  seeded_rrtstar.cpp
  seeded_prm.cpp
  planner_config.cpp
  parameters.cpp
  sampler_parameters.cpp
  diffusion_seed.cpp
  planner_factory.cpp
  validity_scene.cpp
  objectives.cpp
)
# OMPL's CMake config gives variables, no target.
target_include_directories(ompl_ddp_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_ddp_planner PUBLIC ompl_ddp_sampling ompl_ddp_scene ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json
                      PRIVATE ompl_ddp_util yaml-cpp)
