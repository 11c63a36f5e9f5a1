// Scenes with a mesh obstacle (config/scenes/table.yaml) and an octomap (table_octomap.yaml)
// through the whole command line: generate -> train (a tiny model) -> plan -> bench -> run on the
// simulated Panda, whose MuJoCo model holds the table's parts as mesh geoms or its cells as boxes.
#include <fstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../support/run.h"

namespace {

using ompl_ddp::testing::runCommand;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;

std::string ddp(const std::string& args) { return std::string(DDP_EXE) + " " + args; }

class RealScene : public ::testing::TestWithParam<const char*> {};

TEST_P(RealScene, GeneratesTrainsPlansBenchmarksAndRuns) {
  const std::string name = GetParam();
  const std::string scene = sourcePath("config/scenes/" + name + ".yaml");
  TempDir dir("real_scene_" + name);
  auto r = runCommand(ddp("generate --quiet --scene " + scene + " --paths 400 --length 32 --seed 1 --out " + dir.file("d.npz")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scene '" + name + "'"), std::string::npos) << r.output;
  // Straight lines through the table: some hit it (the top and legs are seen), most do not.
  EXPECT_NE(r.output.find("paths hitting an obstacle: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("paths hitting an obstacle: 0.0 %"), std::string::npos) << r.output;
  for (const char* reward : {"dense", "sparse"}) {
    r = runCommand(ddp("train --quiet --data " + dir.file("d.npz") + " --reward " + reward + " --out " + dir.file(std::string(reward) + ".ckpt") +
                       " --steps 20 --arch eqnet --dim 8 --blocks 1 --kernel 3 --orientation progress --prediction x0"
                       " --loss-weighting uniform --pause-both 0 --free-pause 0 --free-pause-start 0"
                       " --batch 8 --diffusion-steps 20 --max-inpaint 2 --threads 1"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  r = runCommand(ddp("plan --scene " + scene + " --models " + dir.path().string() +
                     " --query across --horizon 32 --samples 2 --steps 4 --harmonize 0 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto plan = nlohmann::json::parse(r.output);
  EXPECT_EQ(plan["path"].size(), 33u);
  EXPECT_TRUE(plan.contains("valid"));
  r = runCommand(ddp("bench --quiet --scene " + scene + " --models " + dir.path().string() +
                     " --planners ddp-cfg-dense,RRTConnect --query over --time 0.5 --runs 1 --horizon 32 --samples 2"
                     " --steps 4 --harmonize 0 --out " + dir.file("bench.log") + " --table " + dir.file("bench.md")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream table(dir.file("bench.md"));
  const std::string text((std::istreambuf_iterator<char>(table)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("RRTConnect"), std::string::npos) << text;
  // The simulated Panda goes over the table with a classic planner; the DDP loop runs with the
  // tiny model (which need not reach) against the same MuJoCo model.
  r = runCommand(ddp("run --scene " + scene + " --planner RRTConnect --plan-time 0.3 --query over --time-limit 20 --seed 2 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto run = nlohmann::json::parse(r.output);
  EXPECT_EQ(run["reached"], true) << r.output.substr(0, 400);
  r = runCommand(ddp("run --scene " + scene + " --planner cfg-dense --models " + dir.path().string() +
                     " --query over --time-limit 2 --horizon 32 --samples 2 --steps 4 --harmonize 0 --json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(nlohmann::json::parse(r.output).contains("arm_collisions"));
}

INSTANTIATE_TEST_SUITE_P(MeshAndOctomap, RealScene, ::testing::Values("table", "table_octomap"));

TEST(RealScene, ABadMeshFileIsRefusedNamingTheSceneTheFieldAndTheFile) {
  TempDir dir("real_scene_bad");
  std::ofstream(dir.file("broken.stl")) << "solid broken\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n";
  std::ofstream(dir.file("s.yaml")) << "name: bad\nworkspace: {min: [0.3, -0.25, 0.3], max: [0.5, 0.25, 0.6]}\n"
                                       "obstacles:\n  - {type: mesh, file: broken.stl}\n";
  const auto r = runCommand(ddp("generate --scene " + dir.file("s.yaml") + " --paths 10 --out " + dir.file("d.npz")));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.file("s.yaml") + ": line 4: obstacles[0].file: " + dir.file("broken.stl") + ": "),
            std::string::npos)
      << r.output;
}

}  // namespace
