# Speed claims are benchmarks: run them in Release (the default build type).
add_executable(bench_sampler bench_sampler.cpp)
target_link_libraries(bench_sampler PRIVATE ompl_ddp benchmark::benchmark)
target_compile_definitions(bench_sampler PRIVATE OMPL_DDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ompl_ddp_warnings(bench_sampler)
add_executable(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE ompl_ddp_data benchmark::benchmark)
ompl_ddp_warnings(bench_world)
