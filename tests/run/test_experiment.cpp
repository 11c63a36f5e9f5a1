// The experiment: scenes x pairs x planners x seeds, its table, CSV, JSON, figures and the
// section it adds to RESULTS.md; a planner without its model is skipped with a note.
#include <gtest/gtest.h>

#include <ompl/util/RandomNumbers.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../support/tiny_model.h"
#include "ompl_ddp/run/experiment.h"
#include "ompl_ddp/run/experiment_tables.h"
#include "ompl_ddp/util/atomic_file.h"

namespace ompl_ddp::run {
namespace {

using namespace ompl_ddp::sim;

// OMPL's global generator, seeded once per test process: classic-planner runs repeat exactly.
const bool ompl_seeded = (ompl::RNG::setSeed(7), true);

namespace fs = std::filesystem;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::tinyModels;

ExperimentOptions smallExperiment(const std::string& models_root) {
  ExperimentOptions o;
  o.scene_dir = sourcePath("config/scenes");
  o.scenes = {"scn1"};
  o.models_root = models_root;
  o.planners = {"RRTConnect", "cfg-dense", "cfg-sparse"};
  o.pairs = 1;
  o.seeds = 2;
  o.planner.classic_time_s = 0.2;
  o.planner.sampler.samples = 2;
  o.planner.sampler.steps = 5;
  o.planner.max_plans = 3;
  o.executor.time_limit_s = 8.0;
  o.frame_planners = {"RRTConnect"};
  o.frames.count = 2;
  o.frames.columns = 2;
  o.frames.render.width = 64;
  o.frames.render.height = 48;
  o.progress = false;
  o.command = "test";
  return o;
}

TEST(Experiment, RunsEveryPlannerPairAndSeedAndSkipsAPlannerWithoutItsModel) {
  TempDir dir("experiment");
  // Only the dense model: cfg-sparse is skipped with a note.
  fs::create_directories(dir.file("models/scn1"));
  fs::copy_file(tinyModels().dir + "/dense.ckpt", dir.file("models/scn1/dense.ckpt"));
  const ExperimentResult result = runExperiment(smallExperiment(dir.file("models")));
  ASSERT_EQ(result.scenes.size(), 1u);
  EXPECT_EQ(result.scenes[0].pairs.size(), 1u);
  EXPECT_EQ(result.scenes[0].pairs[0].name, "across") << "the scene's queries come first";
  ASSERT_EQ(result.runs.size(), 4u) << "2 planners x 1 pair x 2 seeds";
  bool noted = false;
  for (const auto& n : result.scenes[0].notes) noted = noted || n.find("cfg-sparse") != std::string::npos;
  EXPECT_TRUE(noted) << "the skipped planner is noted";
  for (const auto& run : result.runs) {
    EXPECT_TRUE(run.error.empty()) << run.error;
    EXPECT_TRUE(run.planner == "RRTConnect" || run.planner == "cfg-dense") << run.planner;
  }
  EXPECT_NE(result.runs[0].seed, result.runs[1].seed);

  const std::string table = experimentTable(result);
  EXPECT_NE(table.find("| RRTConnect |"), std::string::npos) << table;
  EXPECT_NE(table.find("| cfg-dense |"), std::string::npos) << table;
  EXPECT_EQ(table.find("| cfg-sparse |"), std::string::npos) << table;
  const std::string csv = experimentRunsCsv(result);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << "a header and one row per run:\n" << csv;

  ASSERT_EQ(result.frames.size(), 1u) << "RRTConnect's first run is filmed";
  EXPECT_GE(result.frames[0].image.width, 2 * 64) << "two frames side by side";
  EXPECT_GE(result.frames[0].image.height, 48);
  EXPECT_EQ(result.frames[0].times.size(), 2u);

  fs::create_directories(dir.file("docs"));
  util::writeFileAtomically(dir.file("docs/RESULTS.md"), "# Results\n\n<!-- ompl_ddp:more-sections -->\n");
  const std::string plot = std::string(PYTHON3) + " " + PLOT_RUNS_SCRIPT;
  const ExperimentFiles files = writeExperiment(result, dir.file("docs"), plot);
  const auto j = nlohmann::json::parse(util::readFile(files.json));
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_TRUE(j["runs"][0].contains("executed_path"));
  EXPECT_TRUE(fs::exists(dir.file("docs/figures/runs_scn1.png")));
  EXPECT_TRUE(fs::exists(dir.file("docs/figures/frames_scn1_RRTConnect.png")));
  ASSERT_EQ(files.pages.size(), 1u);
  EXPECT_EQ(files.pages[0], dir.file("docs/figures/view_scn1.html"));
  const std::string page = util::readFile(files.pages[0]);
  EXPECT_NE(page.find("\"executed\""), std::string::npos);
  const std::string md = util::readFile(dir.file("docs/RESULTS.md"));
  EXPECT_NE(md.find("runs_scn1.png"), std::string::npos);
  EXPECT_NE(md.find("(figures/view_scn1.html)"), std::string::npos);
  EXPECT_NE(md.find("| RRTConnect |"), std::string::npos);
  EXPECT_EQ(util::readFile(dir.file("docs/sections/closed_loop.md")), files.section) << "kept for later ddp report runs";
  // Writing again replaces the section instead of adding a second one.
  writeExperiment(result, dir.file("docs"), plot);
  const std::string md2 = util::readFile(dir.file("docs/RESULTS.md"));
  EXPECT_EQ(md2.size(), md.size());
}

TEST(Experiment, BadOptionsAreRefusedBeforeAnyRun) {
  ExperimentOptions o = smallExperiment("nowhere");
  o.pairs = 0;
  EXPECT_THROW(runExperiment(o), std::invalid_argument);
  o = smallExperiment("nowhere");
  o.scenes = {"no_such_scene"};
  try {
    runExperiment(o);
    FAIL() << "a missing scene file was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene"), std::string::npos) << e.what();
  }
  o = smallExperiment("nowhere");
  o.seeds = 0;
  EXPECT_THROW(runExperiment(o), std::invalid_argument);
}

}  // namespace
}  // namespace ompl_ddp::run
