// `ddp run`: the JSON of a classic-planner run, the CSV log, and bad input refused with the flag.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../support/run.h"
#include "ompl_ddp/util/atomic_file.h"

namespace {

using ompl_ddp::testing::runCommand;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;

std::string ddpRun(const std::string& args) {
  return std::string(DDP_EXE) + " run --scene " + sourcePath("config/scenes/scn1.yaml") + " " + args;
}

TEST(CliRun, JsonOfAClassicRunAndItsCsvLog) {
  TempDir dir("cli_run");
  const auto r = runCommand(ddpRun("--planner RRTConnect --plan-time 0.2 --start \"0.4 -0.2 0.35\" --goal \"0.4 0.2 0.35\" "
                                   "--time-limit 30 --seed 2 --json --log " + dir.file("run.csv")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key : {"reached", "arm_collisions", "ee_min_clearance", "replans", "sim_time_s", "wall_time_s",
                          "plan_time_ms", "executed_path", "sim_wall_ratio"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["reached"], true);
  EXPECT_EQ(j["plan_time_ms"].size(), j["replans"].get<std::size_t>() + 1);
  const std::string csv = ompl_ddp::util::readFile(dir.file("run.csv"));
  const std::size_t rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(rows, j["control_steps"].get<std::size_t>() + 1) << "a header and one row per control step";
  EXPECT_EQ(csv.rfind("t,", 0), 0u) << csv.substr(0, 80);
}

TEST(CliRun, TheTextReportNamesTheOutcome) {
  const auto r = runCommand(ddpRun("--planner RRT --plan-time 0.2 --query across --time-limit 30"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("RRT in scn1: reached the goal"), std::string::npos) << r.output;
}

TEST(CliRun, BadInputIsRefusedNamingTheFlag) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--planner RRTfast --query across", "--planner"},
      {"--planner RRT --start \"0.4 -0.2 0.35\"", "--start and --goal are required"},
      {"--planner RRT --start \"0.9 -0.2 0.35\" --goal \"0.4 0.2 0.35\"", "--start (0.9, -0.2, 0.35) is outside the workspace"},
      {"--planner RRT --start \"0.4 -0.2 0.35\" --goal \"0.4 0.0 0.35\"", "--goal (0.4, 0, 0.35) is inside obstacle"},
      {"--planner RRT --query nowhere", "--query"},
      {"--planner RRT --query across --start \"0.4 -0.2 0.35\"", "--start excludes --query"},
      {"--planner cfg-dense --query across", "--models DIR is needed"},
      {"--planner RRT --query across --time-limit 0", "--time-limit: must be > 0, got 0"},
      {"--planner RRT --query across --margin -1", "--margin: must be in [0, 1], got -1"},
      {"--planner RRT --query across --simplifier smooth", "--simplifier: smooth not in {max,shortcut}"},
      {"--planner RRTConnect-smoothed --query across", "unknown planner \"RRTConnect-smoothed\""},
      {"--planner RRT --query across --reach fly", "--reach: fly not in {place,move}"},
      {"--planner RRT --query across --frame-count 0", "--frame-count: must be > 0"},
  };
  for (const Case& c : cases) {
    const auto r = runCommand(ddpRun(c.args));
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(CliExperiment, BadMarginsAndPlannersAreRefusedNamingTheFlag) {
  const std::string base = std::string(DDP_EXE) + " experiment --scene-dir " + sourcePath("config/scenes") + " --quiet --no-figures";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--planners RRTConnect-simplified --margin -0.01", "--margin: must be in [0, 1], got -0.01"},
      {"--planners RRTConnect-smoothed", "--planners: unknown planner \"RRTConnect-smoothed\""},
  };
  for (const Case& c : cases) {
    const auto r = runCommand(base + " " + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

}  // namespace
