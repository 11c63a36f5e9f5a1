// ddp run / experiment: the closed loop on the simulated Panda. `run` executes one start/goal
// task with one planner and reports it; `experiment` runs the paper's real-world experiment in
// simulation (scenes x pairs x planners x seeds) and adds its table and figures to RESULTS.md.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "cli.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/run/closed_loop.h"
#include "ompl_ddp/run/experiment.h"
#include "ompl_ddp/run/experiment_tables.h"
#include "ompl_ddp/run/arm_frames.h"
#include "ompl_ddp/view/viewer.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/sim/execution_io.h"
#include "ompl_ddp/sim/frames.h"
#include "ompl_ddp/sim/simulator.h"
#include "ompl_ddp/util/package_data.h"
#include "ompl_ddp/util/shell.h"
#include "ompl_ddp/util/statistics.h"
#include "sampler_flags.h"

namespace ompl_ddp::cli {

namespace {

// OMPL's generator is seeded once per process; 0 is not a seed it takes.
void seedOmpl(std::uint64_t seed) {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967295ull) + 1u);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

struct LoopFlags {
  double time_limit = 60.0;
  double plan_time = 1.0;
  double speed = 0.1;
  int track_states = 64;
  int min_horizon = run::RunPlannerOptions{}.min_horizon;
  int max_plans = 50;
  std::string simplifier = planner::toString(planner::kDefaultSimplifier);
  bool fresh_roadmap = false;
  bool ghost = false;
  bool track_orientation = false;  ///< the command's default, set before add()
  std::string reach = "place";

  void add(CLI::App& cmd) {
    cmd.add_option("--time-limit", time_limit, "Simulated seconds of the task before giving up")
        ->check(positiveNumber())
        ->capture_default_str();
    cmd.add_option("--plan-time", plan_time, "Classic planners: planning time per plan (s); RRT* uses all of it")
        ->check(positiveNumber())
        ->capture_default_str();
    cmd.add_option("--speed", speed, "TCP speed of the setpoints (m/s) on the first plan")->check(positiveNumber())->capture_default_str();
    cmd.add_option("--track-states", track_states, "m: states streamed before replanning")->check(positiveNumber())->capture_default_str();
    cmd.add_option("--min-horizon", min_horizon,
                   "DDP: the horizon shrinks with the distance left, down to this; 0 = every plan at --horizon (the paper's loop)")
        ->check(nonNegativeNumber())
        ->capture_default_str();
    cmd.add_option("--max-plans", max_plans, "Plans per run; then the run stops (stop reason plan_budget)")
        ->check(positiveNumber())
        ->capture_default_str();
    cmd.add_option("--simplifier", simplifier,
                   "How the -simplified planners simplify their paths: max (PathSimplifier::simplifyMax) or shortcut")
        ->check(CLI::IsMember({"max", "shortcut"}))
        ->capture_default_str();
    cmd.add_flag("--fresh-roadmap", fresh_roadmap, "PRM builds a new roadmap every plan (default: keeps it)");
    cmd.add_flag("--ghost-obstacles", ghost, "Obstacles exert no force (contacts are still counted)");
    cmd.add_flag("--track-orientation,!--fixed-orientation", track_orientation,
                 "The hand follows the planned orientation, or holds the experiments' fixed one")
        ->capture_default_str();
    cmd.add_option("--reach", reach, "How the arm gets to the start: place (IK, placed at rest) or move (driven from the ready pose)")
        ->check(CLI::IsMember({"place", "move"}))
        ->capture_default_str();
  }

  void apply(sim::ExecutorOptions& eo, run::RunPlannerOptions& po, sim::PandaModelOptions& mo) const {
    eo.time_limit_s = time_limit;
    eo.speed_mps = speed;
    eo.track_states = track_states;
    eo.track_orientation = track_orientation;
    eo.reach.mode = reach == "move" ? sim::ReachMode::MoveFromHome : sim::ReachMode::Place;
    po.classic_time_s = plan_time;
    po.max_plans = max_plans;
    po.min_horizon = min_horizon;
    po.simplifier = planner::simplifierFromString(simplifier);
    po.keep_prm_roadmap = !fresh_roadmap;
    mo.solid_obstacles = !ghost;
  }
};

std::string plannerName(const std::string& name, const char* flag) {
  try {
    return run::canonicalRunPlanner(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string(flag) + ": " + e.what());
  }
}

// The loop's sampler flags: the preset "loop" and the one margin of every planner (--margin,
// the option table's flag, bounded here so that its message names it).
void addLoopSamplerFlags(CLI::App& cmd, SamplerFlags& flags, std::uint64_t seed) {
  flags.options = run::loopSamplerOptions();
  flags.options.seed = seed;
  flags.options.margin = planner::kDefaultMargin;
  flags.add(cmd, false);
  cmd.get_option("--margin")->check(numberIn(0, 1));
}

struct RunFlags {
  std::string scene, models, planner, log, frames;
  QueryFlags query;
  bool json = false;
  int path_decimation = 50;
  int frame_count = 8;
  LoopFlags loop;
  SamplerFlags flags;
};

// The run in words: how it ended, what the planners did, the files written.
void printRun(const std::string& planner, const scene::Scene& scene, const run::ClosedLoopRun& closed, const RunFlags& opt) {
  const sim::ExecutionResult& r = closed.result;
  const double median_ms = r.plan_time_ms.empty() ? 0.0 : util::median(r.plan_time_ms);
  std::printf("%s in %s: ", planner.c_str(), scene.name.c_str());
  if (r.reached) {
    std::printf("reached the goal in %.1f s of simulated time", r.time_to_goal_s);
  } else {
    std::printf("did not reach the goal (%s after %.1f s of simulated time, %.3f m from it)", sim::toString(r.stop_reason),
                r.sim_time_s, r.final_goal_distance_m);
  }
  std::printf("; %d replans; arm touched an obstacle in %d control steps, end effector in %d; "
              "EE min clearance %.3f m; executed path %.2f m\n",
              r.replans, r.arm_collisions, r.ee_collisions, r.ee_min_clearance, r.path_length_m);
  std::printf("plans: %d (%d valid by the planner's check, %d failed), median %.0f ms; simulated/wall time %.1fx "
              "(%.2f s wall, %.0fx for simulation alone)\n",
              closed.planner_stats.plans, closed.planner_stats.valid_plans, closed.planner_stats.failed_plans, median_ms,
              r.realTimeFactor(), r.wall_time_s, r.simulationRealTimeFactor());
  if (!opt.log.empty()) std::printf("log: %s (%zu rows)\n", opt.log.c_str(), r.log.size());
  if (!opt.frames.empty()) std::printf("frames: %s\n", opt.frames.c_str());
}

void executeRun(RunFlags& opt) {
  const scene::Scene scene = scene::loadScene(opt.scene);
  const std::string planner = plannerName(opt.planner, "--planner");
  auto [start, goal] = resolveQuery(scene, opt.query);
  sim::ExecutorOptions eo;
  run::RunPlannerOptions po;
  sim::PandaModelOptions mo;
  opt.loop.apply(eo, po, mo);
  eo.path_decimation = opt.path_decimation;
  start.orientation = goal.orientation = eo.orientation;
  po.sampler = opt.flags.resolve();
  po.margin_m = po.sampler.margin;

  std::shared_ptr<const sampling::DiffusionSampler> sampler;
  if (run::isDiffusionRunPlanner(planner)) {
    if (opt.models.empty()) throw UsageError("--models DIR is needed for the diffusion planner " + planner);
    sampler = std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(scene),
                                                                 sampling::ModelSet::loadDirectory(opt.models, scene, opt.flags.device));
  }
  seedOmpl(po.sampler.seed);

  sim::Simulator simulator(scene, mo);
  run::ClosedLoopRun closed = run::runClosedLoop(simulator, planner, sampler, start, goal, po.sampler.seed, po, eo);
  closed.query = opt.query.query;
  if (!opt.log.empty()) sim::writeCsvLog(opt.log, closed.result);
  if (!opt.frames.empty()) {
    sim::FrameOptions fo;
    fo.count = opt.frame_count;
    sim::writePng(opt.frames, sim::renderRunFrames(simulator, closed.result, fo).image);
  }
  if (opt.json) {
    std::printf("%s\n", run::toJson(closed, -1).c_str());
    return;
  }
  printRun(planner, scene, closed, opt);
}

void addRun(CLI::App& app) {
  auto opt = std::make_shared<RunFlags>();
  auto* cmd = app.add_subcommand("run", "Execute one start/goal task on the simulated Panda in the receding-horizon loop");
  cmd->add_option("--scene", opt->scene, "Scene file (YAML)")->required();
  cmd->add_option("--planner", opt->planner,
                  "cfg-dense, cfg-sparse, cg, cfg-dense+cg, cfg-sparse+cg (DDP), RRT, RRTstar, PRM, RRTConnect, or one of "
                  "those four with -simplified (its paths through OMPL's PathSimplifier)")
      ->required();
  cmd->add_option("--models", opt->models, "Directory with dense.ckpt and sparse.ckpt (the DDP strategies)");
  opt->query.add(*cmd, "Start position \"x y z\" (the orientation is the experiments' fixed one)", "Goal position \"x y z\"");
  cmd->add_flag("--json", opt->json, "Print one JSON object (with the executed path)");
  cmd->add_option("--log", opt->log, "Write the full per-step log (CSV) to this file");
  cmd->add_option("--frames", opt->frames, "Write rendered frames of the run (PNG sheet) to this file");
  cmd->add_option("--frame-count", opt->frame_count, "Frames in the sheet")->check(positiveNumber())->capture_default_str();
  cmd->add_option("--path-decimation", opt->path_decimation, "Every n-th control step (1 ms) goes into executed_path")
      ->check(positiveNumber())
      ->capture_default_str();
  opt->loop.add(*cmd);
  addLoopSamplerFlags(*cmd, opt->flags, run::loopSamplerOptions().seed);
  cmd->callback([opt]() { executeRun(*opt); });
}

void addExperiment(CLI::App& app) {
  struct Options {
    run::ExperimentOptions experiment;
    std::string planners{"all"};
    std::string frame_planners{"cfg-dense,RRTConnect-simplified"};
    std::string out{"docs"};
    std::string python{"/usr/bin/python3"};
    std::string plot_script{util::packageDataFile("plot_runs.py")};
    bool no_figures{false};
    bool quiet{false};
    LoopFlags loop;
    SamplerFlags flags;
  };
  auto opt = std::make_shared<Options>();
  auto& e = opt->experiment;
  auto* cmd = app.add_subcommand("experiment", "The paper's real-world experiment on the simulated Panda: table and figures into RESULTS.md");
  opt->loop.track_orientation = e.executor.track_orientation;
  cmd->add_option("--scene-dir", e.scene_dir, "Directory of scene files <scene>.yaml")->capture_default_str();
  cmd->add_option("--scenes", e.scenes, "Scenes, comma-separated")->delimiter(',')->capture_default_str();
  cmd->add_option("--models-root", e.models_root, "Directory with <scene>/dense.ckpt and <scene>/sparse.ckpt")
      ->capture_default_str();
  cmd->add_option("--planners", opt->planners, "Comma-separated planners, or ddp, classic, simplified, all")->capture_default_str();
  cmd->add_option("--pairs", e.pairs, "Start/goal pairs per scene: its queries, then crossing pairs")->capture_default_str();
  cmd->add_option("--seeds", e.seeds, "Runs per pair and planner (seeds --seed, --seed + 1, ...)")->capture_default_str();
  cmd->add_option("--query-seed", e.query_seed, "Seed of the crossing pairs")->capture_default_str();
  cmd->add_option("--pair-clearance", e.pair_clearance_m,
                  "Clearance (m) the crossing pairs' start and goal keep; default: the planners' --margin")
      ->check(numberIn(0, 1));
  cmd->add_option("--frames-of", opt->frame_planners, "Planners filmed (first pair, first seed, each scene); \"\" for none")
      ->capture_default_str();
  cmd->add_option("--frame-count", e.frames.count, "Frames per sheet")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output directory: RESULTS.md, data/, figures/, sections/")->capture_default_str();
  cmd->add_option("--python", opt->python, "Python with matplotlib (Debian's is /usr/bin/python3)")->capture_default_str();
  cmd->add_option("--plot-script", opt->plot_script, "The path-plotting script")->capture_default_str();
  cmd->add_flag("--no-figures", opt->no_figures, "No path figures (frames are still rendered)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  opt->loop.add(*cmd);
  addLoopSamplerFlags(*cmd, opt->flags, 1);
  cmd->callback([opt, cmd]() {
    auto& e = opt->experiment;
    try {
      e.planners = run::parseRunPlannerList(opt->planners);
    } catch (const std::invalid_argument& x) {
      throw UsageError(std::string("--planners: ") + x.what());
    }
    e.frame_planners.clear();
    if (!opt->frame_planners.empty()) {
      for (const auto& p : run::parseRunPlannerList(opt->frame_planners)) {
        if (std::find(e.planners.begin(), e.planners.end(), p) == e.planners.end())
          throw UsageError("--frames-of: " + p + " is not among --planners");
        e.frame_planners.push_back(p);
      }
    }
    opt->loop.apply(e.executor, e.planner, e.model);
    e.planner.sampler = opt->flags.resolve();
    e.planner.margin_m = e.planner.sampler.margin;
    e.seed = e.planner.sampler.seed;
    e.device = opt->flags.device;
    e.progress = !opt->quiet;
    e.command = commandLine(*cmd);
    try {
      run::validate(e);
    } catch (const std::invalid_argument& x) {
      throw UsageError(x.what());
    }
    seedOmpl(e.seed);
    const run::ExperimentResult result = run::runExperiment(e);
    const std::string plot = opt->no_figures ? std::string() : opt->python + " " + util::quoteIfNeeded(opt->plot_script);
    const run::ExperimentFiles files = run::writeExperiment(result, opt->out, plot);
    std::printf("%s", run::experimentTable(result).c_str());
    std::printf("%zu runs in %.0f s; wrote %s, %s", result.runs.size(), result.seconds, files.json.c_str(), files.csv.c_str());
    for (const auto& f : files.figures) std::printf(", %s", f.c_str());
    std::printf("; section closed_loop in %s\n", (std::filesystem::path(opt->out) / "RESULTS.md").string().c_str());
  });
}

// A JSON file given to `ddp view`: parse errors name the file.
nlohmann::json readJson(const std::string& file, const char* flag) {
  std::string text;
  try {
    text = util::readFile(file);
  } catch (const std::exception& e) {
    throw UsageError(std::string(flag) + ": " + e.what());
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(std::string(flag) + ": " + file + ": not JSON (" + e.what() + ")");
  }
}

void addView(CLI::App& app) {
  struct Options {
    std::string scene, out, three = view::kThreeDir;
    std::vector<std::string> plans, runs, benches;
    int max_frames = 600;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("view", "Write a 3-D page (one HTML file, no server) of a scene with plans and runs");
  cmd->add_option("--scene", opt->scene, "Scene file (YAML)")->required();
  cmd->add_option("--plan", opt->plans, "A `ddp plan --json` result (repeatable)");
  cmd->add_option("--bench", opt->benches, "A `ddp bench --paths` file: OMPL planners' solution paths (repeatable)");
  cmd->add_option("--run", opt->runs, "A `ddp run --json` result, optionally with its log: RUN.json[,RUN.csv] (repeatable)");
  cmd->add_option("--max-frames", opt->max_frames, "Arm poses kept from a run's log (every k-th row)")
      ->capture_default_str()
      ->check(numberIn(2, 100000));
  cmd->add_option("--three", opt->three, "Folder of three.js (three.min.js, examples/js/controls)")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output page (.html)")->required();
  cmd->callback([opt]() {
    view::ViewerContent c;
    c.scene = scene::loadScene(opt->scene);
    for (const auto& f : opt->plans) c.plans.emplace_back(std::filesystem::path(f).stem().string(), readJson(f, "--plan"));
    for (const auto& f : opt->benches) c.benches.emplace_back(std::filesystem::path(f).stem().string(), readJson(f, "--bench"));
    for (const auto& spec : opt->runs) {
      const auto comma = spec.find(',');
      view::ViewerRun r;
      const std::string file = spec.substr(0, comma);
      r.label = std::filesystem::path(file).stem().string();
      r.result = readJson(file, "--run");
      if (comma != std::string::npos) r.frames = run::armFrames(spec.substr(comma + 1), opt->max_frames);
      c.runs.push_back(r);
    }
    const nlohmann::json data = view::viewerData(c);
    view::writeViewer(opt->out, data, opt->three);
    const view::ViewerCounts n = view::viewerCounts(data);
    std::printf("view %s: scene '%s', %d obstacles, %d paths, %d runs\n", opt->out.c_str(), c.scene.name.c_str(), n.obstacles,
                n.paths, n.runs);
  });
}

}  // namespace

void addRunCommands(CLI::App& app) {
  addView(app);
  addRun(app);
  addExperiment(app);
}

}  // namespace ompl_ddp::cli
