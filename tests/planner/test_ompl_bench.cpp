// `ddp bench`: its log loads into OMPL's ompl_benchmark_statistics database, its summary names
// every planner's raw and simplified paths, every path is simplified and timed, every planner
// keeps the margin, crossing queries, and its arguments are checked.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include <ompl/util/RandomNumbers.h>

#include "../support/run.h"
#include "../support/tiny_model.h"
#include "ompl_ddp/bench/ompl_bench.h"
#include "ompl_ddp/planner/planner_factory.h"
#include "ompl_ddp/planner/seeded_rrtstar.h"
#include "ompl_ddp/planner/state_space.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/statistics.h"

using namespace ompl_ddp;
using ompl_ddp::testing::runCommand;
using ompl_ddp::testing::TempDir;
using ompl_ddp::testing::tinyModels;

namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(OmplBench, PlannerListsExpandAndUnknownNamesAreRefused) {
  EXPECT_EQ(planner::parsePlannerList("cfg-dense, RRTstar,ddp-cg,RRTstar"),
            (std::vector<std::string>{"ddp-cfg-dense", "RRTstar", "ddp-cg"}));
  EXPECT_EQ(planner::parsePlannerList("classic,seeded"),
            (std::vector<std::string>{"RRT", "RRTstar", "PRM", "RRTConnect", "RRTstar-seeded", "InformedRRTstar-seeded", "PRM-seeded"}));
  EXPECT_EQ(planner::parsePlannerList("optimizing,seeded"),
            (std::vector<std::string>{"InformedRRTstar", "BITstar", "RRTstar-seeded", "InformedRRTstar-seeded", "PRM-seeded"}));
  EXPECT_EQ(planner::parsePlannerList("all").size(), 14u);
  EXPECT_EQ(planner::parsePlannerList("ddp").size(), 5u);
  try {
    planner::parsePlannerList("RRT,BIT*");
    FAIL() << "BIT* is not a planner's name (BITstar is)";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"BIT*\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("RRTstar-seeded"), std::string::npos) << e.what();
  }
}

TEST(PlannerFactory, MakesEveryPlannerByItsNameAndRefusesWhatItCannotMake) {
  const scene::Scene scene = scene::loadScene(tinyModels().scene);
  const auto si = std::make_shared<ompl::base::SpaceInformation>(planner::makePositionSpace(scene));
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  planner::PlannerModels models;
  models.sampler = std::make_shared<const sampling::DiffusionSampler>(world, sampling::ModelSet::loadDirectory(tinyModels().dir, scene));
  for (const std::string& name : planner::plannerNames()) {
    const ompl::base::PlannerPtr p = planner::makePlanner(name, si, models);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->getName(), name);
  }
  EXPECT_EQ(planner::ddpStrategy("ddp-cfg-sparse+cg"), sampling::Strategy::CfgSparseCg);
  EXPECT_TRUE(planner::isAnytime("RRTstar-seeded"));
  EXPECT_TRUE(planner::isAnytime("InformedRRTstar-seeded"));
  EXPECT_TRUE(planner::isAnytime("BITstar"));
  EXPECT_FALSE(planner::isAnytime("PRM-seeded"));
  // The seeded Informed RRT* is SeededRRTstar with Informed RRT*'s settings.
  const auto informed = std::dynamic_pointer_cast<planner::SeededRRTstar>(planner::makePlanner("InformedRRTstar-seeded", si, models));
  ASSERT_NE(informed, nullptr);
  EXPECT_TRUE(informed->getInformedSampling());
  EXPECT_TRUE(informed->getTreePruning());
  EXPECT_TRUE(informed->getAdmissibleCostToCome());
  EXPECT_FALSE(informed->getSampleRejection());
  // BIT* is made in SE(3) too (test BITstar.PlansInSE3WithAnObjectiveWhoseSamplerGivesUp).
  const auto se3 = std::make_shared<ompl::base::SpaceInformation>(planner::makeSE3Space(scene));
  EXPECT_NE(planner::makePlanner("BITstar", se3), nullptr);
  EXPECT_FALSE(planner::needsModels("RRTConnect"));
  EXPECT_EQ(planner::parsePlannerList("RRT*"), (std::vector<std::string>{"RRTstar"}));
  EXPECT_THROW(planner::makePlanner("BIT*", si), std::invalid_argument);
  EXPECT_THROW(planner::makePlanner("ddp-cg", si), std::invalid_argument) << "needs a sampler";
  EXPECT_NE(planner::makePlanner("RRT", si), nullptr) << "classic planners need none";
}

TEST(OmplBench, TheLogLoadsIntoOmplBenchmarkStatisticsAsOneExperimentWithTheQueryOfEachRun) {
  TempDir dir("ompl_bench");
  const std::string log = dir.file("bench.log");
  const std::string command = std::string(DDP_EXE) + " bench --scene " + tinyModels().scene + " --models " + tinyModels().dir +
                              " --planners cfg-dense,RRTConnect,RRTstar,RRTstar-seeded,PRM-seeded --query across"
                              " --query across_diagonal --time 0.25 --runs 2 --horizon 32 --samples 4 --steps 10 --quiet"
                              " --margin 0.01 --out " + log + " --table " + dir.file("table.md");
  const auto r = runCommand(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(log)) << r.output;
  for (const std::string planner : {"ddp-cfg-dense", "RRTConnect", "RRTstar", "RRTstar-seeded", "PRM-seeded"}) {
    EXPECT_NE(r.output.find("| " + planner + " |"), std::string::npos) << planner << " missing from the table:\n" << r.output;
    EXPECT_NE(r.output.find("| " + planner + "-simplified |"), std::string::npos) << planner << "-simplified missing:\n"
                                                                                    << r.output;
  }
  EXPECT_EQ(readFile(dir.file("table.md")).find("| planner |") != std::string::npos, true);
  EXPECT_NE(r.output.find("margin 0.01 m"), std::string::npos) << r.output;

  const std::string db = dir.file("bench.db");
  const auto stats = runCommand(std::string(PYTHON3) + " " + OMPL_BENCHMARK_STATISTICS + " " + log + " -d " + db);
  ASSERT_EQ(stats.exit_code, 0) << stats.output;
  EXPECT_EQ(stats.output.find("Traceback"), std::string::npos) << stats.output;
  EXPECT_EQ(stats.output.find("rror"), std::string::npos) << stats.output;

  // Query the database as Planner Arena would: runs per planner and query, and our own columns.
  const std::string query = dir.file("query.py");
  {
    std::ofstream py(query);
    py << "import sqlite3, sys\n"
          "c = sqlite3.connect(sys.argv[1])\n"
          "print('experiments', c.execute('select count(*) from experiments').fetchone()[0])\n"
          "for name, q, n in c.execute('select p.name, r.query, count(*) from runs r join plannerConfigs p "
          "on r.plannerid = p.id group by p.name, r.query order by p.name, r.query'):\n"
          "    print('planner', name, 'query', q, 'runs', n)\n"
          "cols = [x[1] for x in c.execute('pragma table_info(runs)')]\n"
          "for col in ['denoise_time', 'valid_samples', 'first_solution_time', 'min_clearance', 'translational_length',\n"
          "            'length_ratio', 'simplification_time', 'simplified_solution_length', 'simplified_translational_length',\n"
          "            'simplified_min_clearance', 'simplified_path_smoothness', 'time_with_simplification']:\n"
          "    print('column', col, col in cols)\n"
          "print('progress', c.execute('select count(*) from progress').fetchone()[0] > 0)\n"
          "print('queries', c.execute('select queries from experiments').fetchone()[0])\n"
          "print('margin', c.execute('select margin from experiments').fetchone()[0])\n";
  }
  const auto q = runCommand(std::string(PYTHON3) + " " + query + " " + db);
  ASSERT_EQ(q.exit_code, 0) << q.output;
  EXPECT_NE(q.output.find("experiments 1"), std::string::npos) << q.output;
  for (const std::string planner : {"ddp-cfg-dense", "RRTConnect", "RRTstar", "RRTstar-seeded", "PRM-seeded"}) {
    for (const std::string index : {"0", "1"}) {
      EXPECT_NE(q.output.find("planner geometric_" + planner + " query " + index + " runs 2"), std::string::npos)
          << planner << "\n" << q.output;
    }
  }
  for (const std::string col : {"denoise_time", "valid_samples", "first_solution_time", "min_clearance", "translational_length",
                                "length_ratio", "simplification_time", "simplified_solution_length",
                                "simplified_translational_length", "simplified_min_clearance", "simplified_path_smoothness",
                                "time_with_simplification"}) {
    EXPECT_NE(q.output.find("column " + col + " True"), std::string::npos) << q.output;
  }
  EXPECT_NE(q.output.find("progress True"), std::string::npos) << q.output;
  EXPECT_NE(q.output.find("queries across, across_diagonal"), std::string::npos) << q.output;
  EXPECT_NE(q.output.find("margin 0.01"), std::string::npos) << q.output;
}

// scripts/plot_cost_traces.py on two logs of the same queries (the second with a longer budget):
// one figure, and the table of runs within 5 % of each query's best, the planner the logs share
// named with the second's time limit, never-reaching runs counted beyond the limit; a log's
// planners chosen by name.
TEST(OmplBench, TheCostTraceScriptDrawsAndTabulatesTimeToWithinFivePercent) {
  if (runCommand(std::string(PYTHON3) + " -c 'import matplotlib'").exit_code != 0) GTEST_SKIP() << "no matplotlib";
  TempDir dir("cost_traces");
  const std::string base = std::string(DDP_EXE) + " bench --scene " + tinyModels().scene + " --models " + tinyModels().dir +
                           " --query across --runs 2 --horizon 32 --samples 4 --steps 10 --quiet --objective clearance --ompl-seed 1";
  const auto a = runCommand(base + " --planners RRTstar,RRTstar-seeded,RRTConnect --time 0.3 --out " + dir.file("a.log"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = runCommand(base + " --planners RRTstar --time 0.6 --out " + dir.file("b.log"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const std::string png = dir.file("traces.png");
  const auto r = runCommand(std::string(PYTHON3) + " " + OMPL_DDP_SOURCE_DIR + "/scripts/plot_cost_traces.py " + png + " " +
                            dir.file("a.log") + "," + dir.file("b.log"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(png));
  EXPECT_NE(r.output.find("| planner | within 5 % | median time of those (s) | median over all runs (s) |"), std::string::npos)
      << r.output;
  int reaching = 0;  // the run of the best cost is within 5 % of it, at least
  for (const std::string row : {"| RRTstar | ", "| RRTstar-seeded | ", "| RRTstar (0.6 s runs) | "}) {
    const std::size_t at = r.output.find(row);
    ASSERT_NE(at, std::string::npos) << row << " missing:\n" << r.output;
    const std::string line = r.output.substr(at, r.output.find('\n', at) - at);
    EXPECT_NE(line.find("/2 |"), std::string::npos) << "two runs: " << line;
    if (line.find("| 0/2 |") != std::string::npos) {
      const std::string limit = row.find("0.6 s runs") != std::string::npos ? "> 0.6 (the time limit)" : "> 0.3 (the time limit)";
      EXPECT_NE(line.find(limit), std::string::npos) << "never within 5 %: beyond its limit: " << line;
    } else {
      ++reaching;
    }
  }
  EXPECT_GE(reaching, 1) << r.output;
  EXPECT_EQ(r.output.find("| RRTConnect |"), std::string::npos) << "no progress trace: a marker, not a row\n" << r.output;
  // LOG@A+B takes those planners alone from a log; a planner it does not have is named.
  const std::string script = std::string(PYTHON3) + " " + OMPL_DDP_SOURCE_DIR + "/scripts/plot_cost_traces.py " + png + " ";
  const auto some = runCommand(script + dir.file("a.log") + "@RRTstar-seeded+RRTConnect," + dir.file("b.log"));
  ASSERT_EQ(some.exit_code, 0) << some.output;
  EXPECT_NE(some.output.find("| RRTstar-seeded | "), std::string::npos) << some.output;
  EXPECT_NE(some.output.find("| RRTstar | "), std::string::npos) << "b.log's RRT*, now the first of its name\n" << some.output;
  EXPECT_EQ(some.output.find("0.6 s runs"), std::string::npos) << "a.log's RRT* left out\n" << some.output;
  const auto bad = runCommand(script + dir.file("a.log") + "@PRM");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("a.log: no planner PRM (it has: RRTstar, RRTstar-seeded, RRTConnect)"), std::string::npos) << bad.output;
  // A run's trace ends with its final cost at its end: the first run improved to 0.80, the best,
  // after its last sample (0.90), and it counts as within 5 % at its end (2 s), the second not.
  {
    std::ofstream log(dir.file("late.log"));
    log << "Experiment late\n2 seconds per run\n1 planners\ngeometric_RRTstar\n0 common properties\n"
           "4 properties for each run\nquery INTEGER\ntime REAL\nfinal cost REAL\nbest cost REAL\n2 runs\n"
           "0; 2.0; 0.80; 0.80;\n0; 2.0; 1.00; 1.00;\n2 progress properties for each run\ntime REAL\nbest cost REAL\n"
           "2 runs\n0.05,1.20;1.95,0.90;\n0.05,1.10;1.95,1.00;\n.\n";
  }
  const auto late = runCommand(script + dir.file("late.log"));
  ASSERT_EQ(late.exit_code, 0) << late.output;
  EXPECT_NE(late.output.find("| RRTstar | 1/2 | 2.000 | > 2 (the time limit) |"), std::string::npos) << late.output;
}

// Every run's path is also simplified, in the same run: RRT's paths are measurably longer than
// their simplified copies, and the simplification's time is counted in the simplified path's.
TEST(OmplBench, EverySolutionIsSimplifiedAndTheSimplificationIsTimed) {
  TempDir dir("ompl_bench_simplify");
  ompl::RNG::setSeed(5);
  bench::OmplBenchOptions o;
  o.scene_file = tinyModels().scene;
  o.planners = {"RRT"};
  o.queries = {"across"};
  o.time = 0.5;
  o.runs = 4;
  o.margin = 0.0;
  o.out = dir.file("bench.log");
  o.progress = false;
  for (const planner::Simplifier simplifier : {planner::Simplifier::Max, planner::Simplifier::Shortcut}) {
    o.simplifier = simplifier;
    const bench::OmplBenchResult r = bench::runOmplBenchmark(o);
    ASSERT_EQ(r.runs.size(), 4u);
    std::vector<double> gain;
    for (const bench::RunRecord& run : r.runs) {
      ASSERT_TRUE(run.solved);
      EXPECT_TRUE(run.raw.valid);
      EXPECT_TRUE(run.simplified.valid);
      EXPECT_LE(run.simplified.length, run.raw.length + 1e-9);
      EXPECT_GT(run.simplify_time, 0.0);
      EXPECT_LT(run.simplify_time, 0.5);
      EXPECT_LT(run.simplified.smoothness, run.raw.smoothness);
      gain.push_back(run.raw.length / run.simplified.length);
    }
    EXPECT_GT(util::median(gain), 1.1) << "RRT's raw paths are the longer: " << planner::toString(simplifier);
    const std::string log = readFile(o.out);
    for (const char* key : {"simplification time REAL", "simplified translational length REAL", "time with simplification REAL"})
      EXPECT_NE(log.find(key), std::string::npos) << key;
    // The simplified row's time is the run's plus the simplification's.
    const std::string table = bench::formatBenchTable(r);
    std::vector<double> ready;
    for (const bench::RunRecord& run : r.runs) ready.push_back(run.time + run.simplify_time);
    EXPECT_NE(table.find("| RRT-simplified | 4/4 | — | " + util::format("%.3g", util::median(ready)) + " |"), std::string::npos)
        << table;
  }
}

// One margin for every planner: no state of any path a planner returns, raw or simplified,
// comes closer to an obstacle than it, nor the path between states (checked every 5 mm).
TEST(OmplBench, EveryPlannerKeepsTheMargin) {
  TempDir dir("ompl_bench_margin");
  ompl::RNG::setSeed(3);
  bench::OmplBenchOptions o;
  o.scene_file = tinyModels().scene;
  o.model_dir = tinyModels().dir;
  o.planners = planner::parsePlannerList("cg,cfg-dense,classic,seeded");
  o.queries = {"across"};
  o.time = 0.3;
  o.runs = 1;
  o.margin = 0.025;
  o.sampler.horizon = 32;
  o.sampler.samples = 4;
  o.sampler.steps = 10;
  o.out = dir.file("bench.log");
  o.progress = false;
  const bench::OmplBenchResult r = bench::runOmplBenchmark(o);
  const scene::CollisionWorld world(scene::loadScene(o.scene_file));
  int solved = 0;
  for (const bench::RunRecord& run : r.runs) {
    if (!run.solved) continue;
    ++solved;
    for (const bench::PathFigures* f : {&run.raw, &run.simplified}) {
      ASSERT_FALSE(f->path.empty()) << run.planner;
      EXPECT_TRUE(f->valid) << run.planner;
      for (const auto& pose : f->path) EXPECT_GE(world.clearance(pose.position).distance, o.margin) << run.planner;
      EXPECT_GE(f->min_clearance, o.margin - 1e-6) << run.planner;
    }
  }
  EXPECT_GE(solved, 6) << "the classic and seeded planners solve the across query";
}

// --queries N: N crossing queries, drawn as ddp eval draws them in the world of the margin.
TEST(OmplBench, CrossingQueriesAreDrawnInTheWorldOfTheMargin) {
  TempDir dir("ompl_bench_queries");
  bench::OmplBenchOptions o;
  o.scene_file = tinyModels().scene;
  o.planners = {"RRTConnect"};
  o.crossing_queries = 3;
  o.query_seed = 5;
  o.time = 0.3;
  o.runs = 2;
  o.margin = 0.03;
  o.out = dir.file("bench.log");
  o.progress = false;
  const bench::OmplBenchResult r = bench::runOmplBenchmark(o);
  const auto world = std::make_shared<const scene::CollisionWorld>(scene::loadScene(o.scene_file));
  const auto drawn = sampling::crossingQueries(*planner::withMargin(world, o.margin), 3, 5, true);
  ASSERT_EQ(r.queries.size(), 3u);
  ASSERT_EQ(r.runs.size(), 6u);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const bench::RunRecord& run = r.runs[i];
    EXPECT_EQ(run.query_index, static_cast<int>(i / 2)) << "runs of one query follow each other";
    const scene::Query& q = drawn[static_cast<std::size_t>(run.query_index)];
    EXPECT_EQ(run.query, q.name);
    ASSERT_TRUE(run.solved);
    EXPECT_LT((run.raw.path.front().position - q.start.position).norm(), 1e-9);
    EXPECT_LT((run.raw.path.back().position - q.goal.position).norm(), 1e-9);
    EXPECT_GT(world->clearance(q.start.position).distance, o.margin);
    EXPECT_GT(world->clearance(q.goal.position).distance, o.margin);
    EXPECT_GT(run.shortest, 0.0);
    EXPECT_GE(run.raw.length, run.shortest * 0.999);
  }
  EXPECT_NE(bench::formatBenchTable(r).find("3 crossing queries (query seed 5"), std::string::npos);
}

// A preset changes its own options only: ddp bench's margin (3.5 cm, the command's default)
// stays under --preset fast, and a --margin given with it wins.
TEST(OmplBench, APresetKeepsTheBenchMargin) {
  TempDir dir("ompl_bench_preset");
  const std::string base = std::string(DDP_EXE) + " bench --scene " + tinyModels().scene +
                           " --planners RRTConnect --query across --time 0.1 --runs 1 --quiet --out " + dir.file("b.log") +
                           " --table " + dir.file("t.md");
  const auto margin = [&](const std::string& args) {
    const auto r = runCommand(base + " " + args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    std::ifstream in(dir.file("t.md"));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("margin ");
    return at == std::string::npos ? std::string("none") : text.substr(at, text.find(" m,", at) - at);
  };
  EXPECT_EQ(margin(""), "margin 0.035");
  EXPECT_EQ(margin("--preset fast"), "margin 0.035");
  EXPECT_EQ(margin("--preset default"), "margin 0.035");  // changes nothing of the command's own
  EXPECT_EQ(margin("--preset fast --margin 0.01"), "margin 0.01");
  EXPECT_EQ(margin("--margin 0.01 --preset fast"), "margin 0.01");
}

TEST(OmplBench, UnusableArgumentsAreRefusedWithTheirFlag) {
  const std::string base = std::string(DDP_EXE) + " bench --scene " + tinyModels().scene + " --out /tmp/never.log --quiet";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--planners RRT,foo", "--planners: unknown planner \"foo\""},
      {"--planners cfg-dense", "model directory"},
      {"--planners RRT --query nowhere", "nowhere"},
      {"--planners RRT --seed-ratio 2", "--seed-ratio: must be in [0, 1], got 2"},
      {"--planners RRT --time 0", "--time: must be > 0"},
      {"--planners RRT --margin -1", "--margin: must be in [0, 1], got -1"},
      {"--planners RRT --queries 0", "--queries: must be in [1, 10000], got 0"},
      {"--planners RRT --queries 3 --query across", "--query excludes --queries"},
      {"--planners RRT --simplifier smooth", "--simplifier: smooth not in {max,shortcut}"},
      {"--planners RRT --objective time", "--objective: time not in {length,clearance}"},
      {"--planners RRT --objective clearance --clearance-weight -1", "--clearance-weight: must be in [0, 100], got -1"},
      {"--planners RRT --objective clearance --clearance-reference 0", "--clearance-reference"},
  };
  for (const Case& c : cases) {
    const auto r = runCommand(base + " " + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}
