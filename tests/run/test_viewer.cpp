// `ddp view` in a real browser: the page opens from disk in headless Chromium, says it has drawn
// (data-ready with its counts, checked against the input files), logs no error, and its
// screenshot is not blank in the middle. A run log of 60 000 rows opens in under 2 s. Bad input
// files are refused naming the flag and the file.
#include <chrono>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../support/browser.h"
#include "../support/run.h"
#include "../support/tiny_model.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/view/viewer.h"

namespace {

using ompl_ddp::testing::runCommand;
using ompl_ddp::testing::sourcePath;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::Opened;
using ompl_ddp::testing::chromium;
using ompl_ddp::testing::centreInk;
using ompl_ddp::testing::openPage;
using ompl_ddp::testing::tinyModels;

std::string ddp(const std::string& args) { return std::string(DDP_EXE) + " " + args; }

TEST(Viewer, OpensInChromiumWithTheCountsOfItsInputsAndNoError) {
  TempDir dir("viewer");
  const std::string scene = sourcePath("config/scenes/scn1.yaml");
  auto r = runCommand(ddp("plan --scene " + scene + " --models " + tinyModels().dir +
                          " --query across --horizon 32 --samples 3 --steps 4 --harmonize 0 --json > " + dir.file("plan.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = runCommand(ddp("run --scene " + scene + " --planner RRTConnect --plan-time 0.2 --query across --time-limit 10 --seed 2 --json --log " +
                     dir.file("run.csv") + " > " + dir.file("run.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = runCommand(ddp("bench --quiet --scene " + scene + " --planners RRTConnect,RRT --query across --time 0.3 --runs 2 --out " +
                     dir.file("bench.log") + " --paths " + dir.file("bench.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto bench = nlohmann::json::parse(ompl_ddp::util::readFile(dir.file("bench.json")));
  ASSERT_EQ(bench["runs"].size(), 8u);  // 2 planners x 2 runs, each path raw and simplified
  int solved = 0, simplified = 0;
  for (const auto& run : bench["runs"]) {
    solved += run["solved"].get<bool>() ? 1 : 0;
    simplified += run["planner"].get<std::string>().find("-simplified") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(simplified, 4);
  EXPECT_GT(solved, 0);
  const auto plan = nlohmann::json::parse(ompl_ddp::util::readFile(dir.file("plan.json")));
  const auto run = nlohmann::json::parse(ompl_ddp::util::readFile(dir.file("run.json")));
  r = runCommand(ddp("view --scene " + scene + " --plan " + dir.file("plan.json") + " --bench " + dir.file("bench.json") +
                     " --run " + dir.file("run.json") + "," +
                     dir.file("run.csv") + " --out " + dir.file("page.html")));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const Opened o = openPage(dir, dir.file("page.html"));
  ASSERT_TRUE(o.ready.is_object()) << "the page never said it had drawn; console:\n" << o.console;
  EXPECT_EQ(o.ready["obstacles"], 1);                                        // scn1: one box
  // Chosen path, samples, the solved benchmark runs, executed path.
  EXPECT_EQ(o.ready["paths"], 1 + plan["all_samples"].size() + solved + 1);
  EXPECT_EQ(o.ready["runs"], 1);
  EXPECT_EQ(o.errors, "") << o.console;
  EXPECT_EQ(o.console.find("Uncaught"), std::string::npos) << o.console;
  EXPECT_EQ(o.console.find(":ERROR:"), std::string::npos) << o.console;
  EXPECT_FALSE(run["executed_path"].empty());

  const std::string shot = dir.file("shot.png");
  r = runCommand(chromium(dir, dir.file("page.html"), "--screenshot=" + shot) + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 300);
  const double ink = centreInk(shot);
  EXPECT_GT(ink, 0.02) << "the middle of the screenshot is blank (" << ink << " of its pixels drawn)";
}

TEST(Viewer, ARunLogOf60000RowsOpensInUnderTwoSeconds) {
  TempDir dir("viewer_long");
  // A 60 s log at 1 kHz: the arm sweeping joint 1, the TCP along a line.
  std::ofstream csv(dir.file("long.csv"));
  csv << "t,q1,q2,q3,q4,q5,q6,q7,x,y,z\n";
  for (int i = 0; i < 60000; ++i) {
    csv << 0.001 * (i + 1) << "," << -0.5 + 1e-5 * i << ",-0.4,0,-2.3,0,1.9,0.8,0.4,0,0.5\n";
  }
  csv.close();
  const nlohmann::json run = {{"planner", "RRTConnect"}, {"reached", true},
                              {"executed_path", {{0.4, -0.2, 0.5}, {0.4, 0.0, 0.55}, {0.4, 0.2, 0.5}}}, {"contact_points", nlohmann::json::array()}};
  std::ofstream(dir.file("long.json")) << run.dump();
  const auto start = std::chrono::steady_clock::now();
  auto r = runCommand(ddp("view --scene " + sourcePath("config/scenes/scn1.yaml") + " --run " + dir.file("long.json") + "," +
                          dir.file("long.csv") + " --out " + dir.file("long.html")));
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Opened o = openPage(dir, dir.file("long.html"));
  ASSERT_TRUE(o.ready.is_object()) << o.console;
  EXPECT_EQ(o.ready["runs"], 1);
  EXPECT_EQ(o.errors, "") << o.console;
  // The page's own clock: from the start of its navigation (reading the 1.4 MB file, parsing
  // three.js and the data) to its first frame drawn.
  EXPECT_LT(o.ready["ms"].get<double>(), 2000) << "written in " << write_s << " s";
  const std::string page = ompl_ddp::util::readFile(dir.file("long.html"));
  EXPECT_NE(page.find("\"rows\":60000"), std::string::npos);
  EXPECT_NE(page.find("\"every\":100"), std::string::npos) << "60 000 rows thinned to 600 arm poses";
}

TEST(Viewer, BadInputFilesAreRefusedNamingTheFlagAndTheFile) {
  TempDir dir("viewer_bad");
  const std::string scene = sourcePath("config/scenes/scn1.yaml");
  std::ofstream(dir.file("text.json")) << "not json";
  std::ofstream(dir.file("plan.json")) << R"({"strategy": "cfg-dense"})";
  std::ofstream(dir.file("run.json")) << R"({"executed_path": [[0.4, -0.2, 0.5]]})";
  std::ofstream(dir.file("bad.csv")) << "time,a,b\n1,2,3\n";
  const auto refused = [&](const std::string& args, const std::string& text) {
    const auto r = runCommand(ddp("view --scene " + scene + " " + args + " --out " + dir.file("p.html")));
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << args << "\n" << r.output;
  };
  refused("--plan " + dir.file("text.json"), "--plan: " + dir.file("text.json") + ": not JSON");
  refused("--plan " + dir.file("absent.json"), "--plan: ");
  refused("--plan " + dir.file("plan.json"), "plan: not a `ddp plan --json` result (no \"path\")");
  refused("--run " + dir.file("plan.json"), "plan: not a `ddp run --json` result (no \"executed_path\")");
  refused("--bench " + dir.file("plan.json"), "plan: not a `ddp bench --paths` file (no \"runs\")");
  refused("--run " + dir.file("run.json") + "," + dir.file("bad.csv"), dir.file("bad.csv") + ": not a `ddp run --log` file");
  refused("--run " + dir.file("run.json") + " --three " + dir.file("nothing"),
          dir.file("nothing") + "/three.min.js: three.js not found (install Debian's libjs-three)");
}

}  // namespace

// The simulator records the executed path every few milliseconds: the page keeps at most
// view::kMaxExecutedPoints of its poses, the first and the last among them.
TEST(Viewer, ALongExecutedPathIsThinnedKeepingItsEnds) {
  nlohmann::json result = {{"planner", "RRT"}, {"reached", true}, {"executed_path", nlohmann::json::array()}};
  for (int i = 0; i <= 6000; ++i) result["executed_path"].push_back({0.3 + 1e-5 * i, -0.2, 0.4123456});
  ompl_ddp::view::ViewerContent c;
  c.scene = ompl_ddp::scene::loadScene(sourcePath("config/scenes/scn1.yaml"));
  c.runs.push_back({"run", result, nullptr});
  const auto data = ompl_ddp::view::viewerData(c);
  const auto& drawn = data["runs"][0]["executed"];
  EXPECT_EQ(drawn.size(), 547u);  // every 11th of 6001 poses, and the last
  EXPECT_LE(drawn.size(), ompl_ddp::view::kMaxExecutedPoints);
  EXPECT_EQ(drawn.front(), nlohmann::json({0.3, -0.2, 0.4123}));
  EXPECT_EQ(drawn.back(), nlohmann::json({0.36, -0.2, 0.4123}));
  EXPECT_EQ(drawn[1][0].get<double>(), 0.3001);
}
