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

void addBench(CLI::App& app) {
  struct Options {
    std::string scene, models, planners = "all", out, table, paths, seed_strategy = "cg";
    std::string simplifier = planner::toString(planner::kDefaultSimplifier);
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
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bench", "Benchmark DDP against OMPL's planners with ompl::tools::Benchmark");
  cmd->add_option("--scene", opt->scene, "Scene file (YAML) with queries")->required();
  cmd->add_option("--models", opt->models, "Directory with dense.ckpt and sparse.ckpt (DDP and seeded planners)");
  cmd->add_option("--planners", opt->planners,
                  "Comma-separated: ddp-cfg-dense ddp-cfg-sparse ddp-cg ddp-cfg-dense+cg ddp-cfg-sparse+cg (or without "
                  "ddp-), RRT RRTstar PRM RRTConnect RRTstar-seeded PRM-seeded, or all, ddp, classic, seeded")
      ->capture_default_str();
  cmd->add_option("--time", opt->time, "Seconds per run")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--runs", opt->runs, "Runs per planner and query")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--out", opt->out, "Benchmark log: one experiment, every query's runs (run property query)")->required();
  CLI::Option* named = cmd->add_option("--query", opt->queries, "Only this query of the scene (repeatable; default: all)");
  cmd->add_option("--queries", opt->crossing_queries,
                  "N random crossing queries instead of the scene's, drawn as ddp eval draws them (start and goal keep the margin)")
      ->check(numberIn(1, 10000))
      ->excludes(named);
  cmd->add_option("--query-seed", opt->query_seed, "Seed of the crossing queries")->capture_default_str();
  cmd->add_flag("--same-orientation", opt->same_orientation,
                "Crossing queries at the scene's default orientation (default: every second with random orientations, as ddp eval)");
  cmd->add_option("--simplifier", opt->simplifier,
                  "How every solution path is simplified after its run: max (PathSimplifier::simplifyMax) or shortcut")
      ->check(CLI::IsMember({"max", "shortcut"}))
      ->capture_default_str();
  cmd->add_option("--table", opt->table, "Also write the markdown summary to this file");
  cmd->add_option("--paths", opt->paths, "Also write every run's solution path as JSON (for `ddp view --bench`)");
  cmd->add_option("--seed-strategy", opt->seed_strategy, "DDP strategy of the seeded planners' batch")->capture_default_str();
  cmd->add_option("--seed-ratio", opt->seed_ratio, "Fraction of the seeded planners' samples drawn from diffusion paths")
      ->check(numberIn(0, 1))
      ->capture_default_str();
  cmd->add_option("--seed-spread", opt->seed_spread, "Std. dev. (m) of the jitter of diffusion samples")
      ->check(nonNegativeNumber())
      ->capture_default_str();
  cmd->add_flag("--first-solution", opt->first_solution,
                "Give RRT* an infinite cost threshold so it stops at its first solution (default: anytime)");
  cmd->add_flag("--position-only", opt->position_only, "Plan positions in R^3 instead of poses in SE(3)");
  cmd->add_option("--ompl-seed", opt->ompl_seed, "Seed of OMPL's random generator (0 = OMPL chooses)")->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "No progress lines");
  cmd->add_flag("--verbose", opt->verbose, "OMPL's informational messages");
  opt->flags.options.margin = planner::kDefaultMargin;
  opt->flags.add(*cmd, false);
  cmd->get_option("--margin")->check(numberIn(0, 1));
  cmd->callback([opt]() {
    if (opt->ompl_seed > 0) ompl::RNG::setSeed(opt->ompl_seed);
    ompl::msg::setLogLevel(opt->verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
    bench::OmplBenchOptions o;
    o.scene_file = opt->scene;
    o.model_dir = opt->models;
    try {
      o.planners = planner::parsePlannerList(opt->planners);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--planners: ") + e.what());
    }
    try {
      o.seed_strategy = sampling::strategyFromString(opt->seed_strategy);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--seed-strategy: ") + e.what());
    }
    o.queries = opt->queries;
    o.crossing_queries = opt->crossing_queries;
    o.query_seed = opt->query_seed;
    o.vary_orientation = !opt->same_orientation;
    o.simplifier = planner::simplifierFromString(opt->simplifier);
    o.time = opt->time;
    o.runs = opt->runs;
    o.out = opt->out;
    o.sampler = opt->flags.resolve();
    o.margin = o.sampler.margin;
    o.mix.ratio = opt->seed_ratio;
    o.mix.spread = opt->seed_spread;
    o.anytime = !opt->first_solution;
    o.position_only = opt->position_only;
    o.progress = !opt->quiet;
    o.device = opt->flags.device;
    const bench::OmplBenchResult r = bench::runOmplBenchmark(o);
    const std::string table = bench::formatBenchTable(r);
    std::printf("%s", table.c_str());
    std::fprintf(stderr, "wrote %s\n", r.log.c_str());
    if (!opt->table.empty()) {
      std::ofstream f(opt->table);
      f << table;
      if (!f) throw std::runtime_error(opt->table + ": could not write the table");
    }
    if (!opt->paths.empty()) util::writeFileAtomically(opt->paths, bench::benchPathsJson(r).dump());
  });
}

}  // namespace

void addPlannerCommands(CLI::App& app) { addBench(app); }

}  // namespace ompl_ddp::cli
