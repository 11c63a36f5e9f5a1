# Short programs to copy from: DdpPlanner in a SimpleSetup, RRT* seeded with diffusion, and the
# general model in a SimpleSetup whose obstacles are a lambda (default models/general).
# Run them from the repository root (they default to models/scn1 and config/scenes/scn1.yaml).
foreach(demo ddp_simple_setup seed_rrtstar general_model)
  add_executable(demo_${demo} ${demo}.cpp)
  target_link_libraries(demo_${demo} PRIVATE ompl_ddp)
  ompl_ddp_warnings(demo_${demo})
endforeach()
