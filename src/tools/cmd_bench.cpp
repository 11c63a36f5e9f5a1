// ddp bench: DDP against RRT, RRT*, PRM and RRTConnect (and the diffusion-seeded RRT* and PRM)
// through ompl::tools::Benchmark, one clearance margin for all, every path raw and simplified;
// a log for ompl_benchmark_statistics and a markdown summary.
#include <cstdio>
#include <fstream>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "cli.h"
#include "ompl_ddp/bench/ompl_bench.h"
#include "ompl_ddp/util/atomic_file.h"
#include "sampler_flags.h"

namespace ompl_ddp::cli {

namespace {

struct BenchFlags {
  std::string scene, models, planners = "all", out, table, paths, seed_strategy = "cg";
  std::string simplifier = planner::toString(planner::kDefaultSimplifier);
  std::string objective = "length";
  planner::ClearanceTerm clearance;
  std::vector<std::string> queries;
  int crossing_queries = 0;
  std::uint64_t query_seed = 1;
  bool same_orientation = false;
  double time = 2.0;
  int runs = 5;
  double seed_ratio = 0.5, seed_spread = 0.01;
  bool first_solution = false, position_only = false, quiet = false, verbose = false;
  std::uint32_t ompl_seed = 0;
  SamplerFlags flags;
};

// The problem: scene, models, planners, budget, queries, simplification and outputs.
void addProblemFlags(CLI::App* cmd, BenchFlags& f) {
  cmd->add_option("--scene", f.scene, "Scene file (YAML) with queries")->required();
  cmd->add_option("--models", f.models, "Directory with dense.ckpt and sparse.ckpt (DDP and seeded planners)");
  cmd->add_option("--planners", f.planners,
                  "Comma-separated: ddp-cfg-dense ddp-cfg-sparse ddp-cg ddp-cfg-dense+cg ddp-cfg-sparse+cg (or without "
                  "ddp-), RRT RRTstar PRM RRTConnect InformedRRTstar BITstar RRTstar-seeded InformedRRTstar-seeded PRM-seeded, or all, "
                  "ddp, classic, optimizing, seeded")
      ->capture_default_str();
  cmd->add_option("--time", f.time, "Seconds per run")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--runs", f.runs, "Runs per planner and query")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--out", f.out, "Benchmark log: one experiment, every query's runs (run property query)")->required();
  CLI::Option* named = cmd->add_option("--query", f.queries, "Only this query of the scene (repeatable; default: all)");
  cmd->add_option("--queries", f.crossing_queries,
                  "N random crossing queries instead of the scene's, drawn as ddp eval draws them (start and goal keep the margin)")
      ->check(numberIn(1, 10000))
      ->excludes(named);
  cmd->add_option("--query-seed", f.query_seed, "Seed of the crossing queries")->capture_default_str();
  cmd->add_flag("--same-orientation", f.same_orientation,
                "Crossing queries at the scene's default orientation (default: every second with random orientations, as ddp eval)");
  cmd->add_option("--simplifier", f.simplifier,
                  "How every solution path is simplified after its run: max (PathSimplifier::simplifyMax) or shortcut")
      ->check(CLI::IsMember({"max", "shortcut"}))
      ->capture_default_str();
  cmd->add_option("--objective", f.objective,
                  "Every planner's objective: length, or clearance (length + weight x the clearance shortfall, docs/PLANNER.md)")
      ->check(CLI::IsMember({"length", "clearance"}))
      ->capture_default_str();
  cmd->add_option("--clearance-weight", f.clearance.weight, "With --objective clearance: the weight w of the clearance term")
      ->check(numberIn(0, 100))
      ->capture_default_str();
  cmd->add_option("--clearance-reference", f.clearance.reference,
                  "With --objective clearance: the clearance (m) beyond which a state costs nothing extra")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd->add_option("--table", f.table, "Also write the markdown summary to this file");
  cmd->add_option("--paths", f.paths, "Also write every run's solution path as JSON (for `ddp view --bench`)");
}

// The seeded planners, OMPL's own settings and the output's verbosity.
void addPlannerFlags(CLI::App* cmd, BenchFlags& f) {
  cmd->add_option("--seed-strategy", f.seed_strategy, "DDP strategy of the seeded planners' batch")->capture_default_str();
  cmd->add_option("--seed-ratio", f.seed_ratio, "Fraction of the seeded planners' samples drawn from diffusion paths")
      ->check(numberIn(0, 1))
      ->capture_default_str();
  cmd->add_option("--seed-spread", f.seed_spread, "Std. dev. (m) of the jitter of diffusion samples")
      ->check(nonNegativeNumber())
      ->capture_default_str();
  cmd->add_flag("--first-solution", f.first_solution,
                "Give RRT* an infinite cost threshold so it stops at its first solution (default: anytime)");
  cmd->add_flag("--position-only", f.position_only, "Plan positions in R^3 instead of poses in SE(3)");
  cmd->add_option("--ompl-seed", f.ompl_seed, "Seed of OMPL's random generator (0 = OMPL chooses)")->capture_default_str();
  cmd->add_flag("--quiet", f.quiet, "No progress lines");
  cmd->add_flag("--verbose", f.verbose, "OMPL's informational messages");
}

bench::OmplBenchOptions benchOptions(BenchFlags& f) {
  bench::OmplBenchOptions o;
  o.scene_file = f.scene;
  o.model_dir = f.models;
  try {
    o.planners = planner::parsePlannerList(f.planners);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--planners: ") + e.what());
  }
  try {
    o.seed_strategy = sampling::strategyFromString(f.seed_strategy);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--seed-strategy: ") + e.what());
  }
  o.queries = f.queries;
  o.crossing_queries = f.crossing_queries;
  o.query_seed = f.query_seed;
  o.vary_orientation = !f.same_orientation;
  o.simplifier = planner::simplifierFromString(f.simplifier);
  o.objective = planner::objectiveFromString(f.objective);
  o.clearance = f.clearance;
  o.time = f.time;
  o.runs = f.runs;
  o.out = f.out;
  o.sampler = f.flags.resolve();
  o.margin = o.sampler.margin;
  o.mix.ratio = f.seed_ratio;
  o.mix.spread = f.seed_spread;
  o.anytime = !f.first_solution;
  o.position_only = f.position_only;
  o.progress = !f.quiet;
  o.device = f.flags.device;
  return o;
}

void runBench(BenchFlags& f) {
  if (f.ompl_seed > 0) ompl::RNG::setSeed(f.ompl_seed);
  ompl::msg::setLogLevel(f.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
  const bench::OmplBenchResult r = bench::runOmplBenchmark(benchOptions(f));
  const std::string table = bench::formatBenchTable(r);
  std::printf("%s", table.c_str());
  std::fprintf(stderr, "wrote %s\n", r.log.c_str());
  if (!f.table.empty()) {
    std::ofstream out(f.table);
    out << table;
    if (!out) throw std::runtime_error(f.table + ": could not write the table");
  }
  if (!f.paths.empty()) util::writeFileAtomically(f.paths, bench::benchPathsJson(r).dump());
}

void addBench(CLI::App& app) {
  auto f = std::make_shared<BenchFlags>();
  auto* cmd = app.add_subcommand("bench", "Benchmark DDP against OMPL's planners with ompl::tools::Benchmark");
  addProblemFlags(cmd, *f);
  addPlannerFlags(cmd, *f);
  f->flags.options.margin = planner::kDefaultMargin;
  f->flags.add(*cmd, false);
  cmd->get_option("--margin")->check(numberIn(0, 1));
  cmd->callback([f]() { runBench(*f); });
}

}  // namespace

void addPlannerCommands(CLI::App& app) { addBench(app); }

}  // namespace ompl_ddp::cli
