// What is installed works from where it is installed: `cmake --install` into a fresh prefix,
// then that prefix's ddp runs `ddp report` on the tiny models and plots with the script
// installed beside it, found from the program's own place rather than a compiled-in path.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/run.h"
#include "../support/tiny_model.h"

using namespace ompl_ddp::testing;
namespace fs = std::filesystem;

namespace {

const char* kPython = "/usr/bin/python3";

}  // namespace

TEST(InstalledTree, ReportWritesFiguresWithTheInstalledScript) {
  TempDir dir("installed_tree");
  const fs::path prefix = dir.path() / "prefix";
  CommandResult r = runCommand(std::string(CMAKE_EXE) + " --install " + OMPL_DDP_BINARY_DIR + " --prefix " + prefix.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string ddp = (prefix / "bin" / "ddp").string();
  const std::string script = (prefix / "share" / "ompl_ddp" / "plot_studies.py").string();
  ASSERT_TRUE(fs::exists(script));
  EXPECT_TRUE(fs::exists(prefix / "share" / "ompl_ddp" / "plot_runs.py"));
  r = runCommand(ddp + " report --help");
  ASSERT_EQ(r.exit_code, 0) << r.output;  // also: the installed ddp finds its libraries
  EXPECT_NE(r.output.find(script), std::string::npos) << "the default plotting script is not the installed one:\n" << r.output;

  if (runCommand(std::string(kPython) + " -c 'import matplotlib, numpy'").exit_code != 0) {
    GTEST_SKIP() << "no matplotlib in " << kPython << ": the installed plotting script not run";
  }
  const fs::path models = dir.path() / "models" / "scn1";
  fs::create_directories(models);
  for (const char* f : {"dense.ckpt", "sparse.ckpt"}) fs::create_symlink(fs::path(tinyModels().dir) / f, models / f);
  const fs::path docs = dir.path() / "docs";
  r = runCommand(ddp + " report --quiet --three '' --scene-dir " + sourcePath("config/scenes") + " --models " +
                 dir.file("models") + " --out " + docs.string() +
                 " --scenes scn1 --queries across --paths 2 --batch 2 --steps 2 --horizons 16,24 --returns -0.1,-0.001"
                 " --goal-repeats 2 --repeat-horizon 24 --repeat-counts 1,2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(", 4 figure(s),"), std::string::npos) << r.output;
  for (const char* f : {"scn1_horizon_return_across.png", "scn1_sparse_horizon_across.png", "scn1_goal_repeats_across.png",
                        "scn1_3d_across.png"}) {
    EXPECT_TRUE(fs::exists(docs / "figures" / f)) << f;
  }
}
