# util: crash-safe file writes, the progress bar, formatting, shell quoting, statistics, number
# parsing, hashing, JSON field lists, the sections of the results document and where the
# package's installed files are; the base every other stage stands on.
ompl_ddp_library(ompl_ddp_util
  atomic_file.cpp
  progress.cpp
  format.cpp
  shell.cpp
  statistics.cpp
  parse.cpp
  report_sections.cpp
  package_data.cpp
)
# The data directory relative to the program: installed (bin -> share/ompl_ddp) and in the
# build tree (see the top-level CMakeLists.txt).
target_compile_definitions(ompl_ddp_util PRIVATE OMPL_DDP_DATA_FROM_BIN="${OMPL_DDP_DATA_FROM_BIN}"
                           OMPL_DDP_BUILD_DATA_FROM_BIN="${OMPL_DDP_BUILD_DATA_FROM_BIN}")
# util/json.h: Eigen and nlohmann_json, header-only.
target_link_libraries(ompl_ddp_util PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
