cmake_minimum_required(VERSION 3.16)
project(ompl_ddp VERSION 0.1.0 LANGUAGES C CXX)

# ompl_ddp: a Denoising Diffusion Planner as an OMPL planner.
# One library per folder of src/, each built by the folder's own CMakeLists.txt, in the order the
# data flows (a stage links only the stages before it):
#   ompl_ddp_util, ompl_ddp_geometry, ompl_ddp_scene, ompl_ddp_data      Eigen, FCL, yaml-cpp
#   ompl_ddp_model, ompl_ddp_sampling (libtorch), ompl_ddp_planner (OMPL), ompl_ddp_bench
#   ompl_ddp_sim (MuJoCo), ompl_ddp_run (the planners on the simulated robot)
# Users link the bundles ompl_ddp::ompl_ddp_core (util to data), ompl_ddp::ompl_ddp (core to
# bench) and ompl_ddp::ompl_ddp_sim / ompl_ddp::ompl_ddp_run for the simulator.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMPL_DDP_WERROR "Treat warnings in the project's own code as errors" OFF)
option(OMPL_DDP_BUILD_TESTS "Build the test suite" ON)
option(OMPL_DDP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OMPL_DDP_WITH_TORCH "Build the diffusion model, sampler and planner (needs libtorch and OMPL)" ON)
option(OMPL_DDP_WITH_SIM "Build the MuJoCo simulator (needs MuJoCo)" ON)
option(OMPL_DDP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMPL_DDP_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)

set(OMPL_DDP_WARNINGS -Wall -Wextra)
if(OMPL_DDP_WERROR)
  list(APPEND OMPL_DDP_WARNINGS -Werror)
endif()
if(OMPL_DDP_SANITIZE OR OMPL_DDP_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OMPL_DDP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OMPL_DDP_FUZZ needs clang: cmake -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
# The installed programs and libraries find the package's libraries relative to themselves,
# so that a tree installed with `cmake --install build --prefix DIR` runs from DIR.
file(RELATIVE_PATH OMPL_DDP_LIB_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${OMPL_DDP_LIB_FROM_BIN}")

# The plotting scripts that ddp runs are installed in <prefix>/share/ompl_ddp and found from
# ddp's own place (util/package_data.h); the build tree keeps copies in build/share/ompl_ddp,
# beside build/ddp, so that both find them the same way.
set(OMPL_DDP_SCRIPTS scripts/plot_studies.py scripts/plot_runs.py)
set(OMPL_DDP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/ompl_ddp)
file(RELATIVE_PATH OMPL_DDP_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/ompl_ddp)
set(OMPL_DDP_BUILD_DATA_FROM_BIN share/ompl_ddp)
foreach(script ${OMPL_DDP_SCRIPTS})
  get_filename_component(name ${script} NAME)
  configure_file(${script} ${CMAKE_BINARY_DIR}/${OMPL_DDP_BUILD_DATA_FROM_BIN}/${name} COPYONLY)
endforeach()

# Helper: project warnings on a target, without touching third-party headers (all system).
function(ompl_ddp_warnings target)
  target_compile_options(${target} PRIVATE ${OMPL_DDP_WARNINGS})
endfunction()

# Helper for the folders: library NAME from the given sources, with the alias ompl_ddp::NAME,
# the public headers of include/, the project's warnings, installed with the package.
function(ompl_ddp_library name)
  add_library(${name} ${ARGN})
  add_library(ompl_ddp::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  ompl_ddp_warnings(${name})
  set_property(GLOBAL APPEND PROPERTY OMPL_DDP_EXPORTED ${name})
endfunction()

# Helper: an interface library NAME that bundles the given libraries, exported like them.
function(ompl_ddp_bundle name)
  add_library(${name} INTERFACE)
  add_library(ompl_ddp::${name} ALIAS ${name})
  target_link_libraries(${name} INTERFACE ${ARGN})
  set_property(GLOBAL APPEND PROPERTY OMPL_DDP_EXPORTED ${name})
endfunction()

# ---------------------------------------------------------------- the stages
# The libtorch stages are also built for the fuzz harnesses of the checkpoint loader and the
# planner parameters, which the fuzz build (without OMPL_DDP_WITH_TORCH) instruments.
set(OMPL_DDP_TORCH_STAGES ${OMPL_DDP_WITH_TORCH})
if(OMPL_DDP_FUZZ)
  set(OMPL_DDP_TORCH_STAGES ON)
endif()

add_subdirectory(src/util)
add_subdirectory(src/geometry)
add_subdirectory(src/scene)
add_subdirectory(src/data)
add_subdirectory(src/view)
ompl_ddp_bundle(ompl_ddp_core ompl_ddp_util ompl_ddp_geometry ompl_ddp_scene ompl_ddp_data)
if(OMPL_DDP_TORCH_STAGES)
  find_package(Torch REQUIRED)
  find_package(ompl REQUIRED)
  add_subdirectory(src/model)
  add_subdirectory(src/sampling)
  add_subdirectory(src/planner)
endif()
if(OMPL_DDP_WITH_TORCH)
  add_subdirectory(src/bench)
  ompl_ddp_bundle(ompl_ddp ompl_ddp_core ompl_ddp_view ompl_ddp_model ompl_ddp_sampling ompl_ddp_planner ompl_ddp_bench)
endif()
if(OMPL_DDP_WITH_SIM)
  add_subdirectory(src/sim)
endif()
if(OMPL_DDP_WITH_TORCH AND OMPL_DDP_WITH_SIM)
  add_subdirectory(src/run)
endif()
add_subdirectory(src/tools)

# ---------------------------------------------------------------- tests, benchmarks, demos
if(OMPL_DDP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMPL_DDP_BUILD_BENCHMARKS AND OMPL_DDP_WITH_TORCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(OMPL_DDP_BUILD_TESTS OR OMPL_DDP_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(OMPL_DDP_WITH_TORCH)
  add_subdirectory(demos)
endif()

# ---------------------------------------------------------------- install + package config
include(CMakePackageConfigHelpers)
get_property(OMPL_DDP_EXPORTED GLOBAL PROPERTY OMPL_DDP_EXPORTED)
install(TARGETS ${OMPL_DDP_EXPORTED} ddp EXPORT ompl_ddpTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ompl_ddp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${OMPL_DDP_SCRIPTS} DESTINATION ${OMPL_DDP_INSTALL_DATADIR})
install(EXPORT ompl_ddpTargets NAMESPACE ompl_ddp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_ddp)
configure_package_config_file(cmake/ompl_ddpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ompl_ddpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_ddp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ompl_ddpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ompl_ddpConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ompl_ddpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_ddp)
