# sampling: the reverse process (inpainting, classifier-free guidance, cost guidance, the five
# strategies, strided sampling, best-of-n) and the evaluation of sampled paths.
ompl_ddp_library(ompl_ddp_sampling
  cost.cpp
  distill.cpp
  evaluate.cpp
  option_table.cpp
  quality.cpp
  reverse_process.cpp
  sampler.cpp
)
target_include_directories(ompl_ddp_sampling PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ompl_ddp_sampling PUBLIC ompl_ddp_model ompl_ddp_scene ompl_ddp_geometry
                      PRIVATE ompl_ddp_util ${TORCH_LIBRARIES})
