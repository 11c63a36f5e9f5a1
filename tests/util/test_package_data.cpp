// Where ddp finds its plotting scripts: the build tree's copy beside the program, else the
// installed one relative to <prefix>/bin, never a path into the source tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../support/run.h"
#include "ompl_ddp/util/package_data.h"

using namespace ompl_ddp::util;
using ompl_ddp::testing::TempDir;
namespace fs = std::filesystem;

TEST(PackageData, InstalledProgramFindsTheScriptUnderShare) {
  TempDir prefix("package_data_installed");
  fs::create_directories(prefix.path() / "share" / "ompl_ddp");
  std::ofstream(prefix.path() / "share" / "ompl_ddp" / "plot.py") << "\n";
  EXPECT_EQ(packageDataFile("plot.py", prefix.file("bin/ddp")), prefix.file("share/ompl_ddp/plot.py"));
  // Missing: still the installed place, for the error to name.
  EXPECT_EQ(packageDataFile("absent.py", prefix.file("bin/ddp")), prefix.file("share/ompl_ddp/absent.py"));
}

TEST(PackageData, BuildTreeProgramFindsTheCopyBesideIt) {
  TempDir build("package_data_build");
  fs::create_directories(build.path() / "share" / "ompl_ddp");
  std::ofstream(build.path() / "share" / "ompl_ddp" / "plot.py") << "\n";
  EXPECT_EQ(packageDataFile("plot.py", build.file("ddp")), build.file("share/ompl_ddp/plot.py"));
}

TEST(PackageData, TheRunningProgramIsKnown) {
  const std::string exe = executablePath();
  ASSERT_FALSE(exe.empty());
  EXPECT_TRUE(fs::equivalent(exe, "/proc/self/exe")) << exe;
  // This test's own build tree holds the copies that build/ddp finds.
  EXPECT_TRUE(fs::exists(packageDataFile("plot_studies.py", std::string(OMPL_DDP_BINARY_DIR) + "/ddp")));
}
