# scene: YAML scene files, mesh and octomap files, the FCL world (signed distance, nearest points), rewards and returns.
ompl_ddp_library(ompl_ddp_scene
  scene.cpp
  world.cpp
  obstacle_files.cpp
  mesh_import.cpp
  reward.cpp
  shortest_path.cpp
  scene_json.cpp
  distance_grid.cpp
  random_scenes.cpp
)
target_link_libraries(ompl_ddp_scene PUBLIC ompl_ddp_geometry fcl nlohmann_json::nlohmann_json PRIVATE ompl_ddp_util yaml-cpp assimp::assimp ${OCTOMAP_LIBRARIES})
target_include_directories(ompl_ddp_scene PRIVATE ${OCTOMAP_INCLUDE_DIRS})
