# model: the denoising networks (temporal U-Net, Eq-Net), the noise schedule, training and checkpoints. libtorch lives here
# and in sampling/ only; its headers stay behind the private headers of these two folders,
# which sampling/ reaches through the PRIVATE include directory src/ ("model/network.h").
ompl_ddp_library(ompl_ddp_model
  checkpoint.cpp
  config.cpp
  compute.cpp
  model_description.cpp
  model_json.cpp
  network.cpp
  normalizer.cpp
  scene_features.cpp
  schedule.cpp
  trainer.cpp
  training_data.cpp
)
target_include_directories(ompl_ddp_model PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ompl_ddp_model PUBLIC ompl_ddp_data ompl_ddp_scene
                      PRIVATE ompl_ddp_util ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
