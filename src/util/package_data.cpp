#include "ompl_ddp/util/package_data.h"

#include <filesystem>
#include <system_error>

namespace ompl_ddp::util {

namespace fs = std::filesystem;

std::string executablePath() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.string();
}

std::string packageDataFile(const std::string& name, const std::string& exe) {
  const fs::path dir = fs::path(exe).parent_path();
  // The build tree's copy first: a build directory that sits in an install prefix (say
  // cmake --install build --prefix .) would otherwise run the installed, older scripts. An
  // installed program has no share/ beside it.
  const fs::path build_copy = dir / OMPL_DDP_BUILD_DATA_FROM_BIN / name;
  if (fs::exists(build_copy)) return build_copy.string();
  return (dir / OMPL_DDP_DATA_FROM_BIN / name).lexically_normal().string();
}

}  // namespace ompl_ddp::util
