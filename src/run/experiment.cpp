#include "ompl_ddp/run/experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "ompl_ddp/model/model_description.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/sim/kinematics.h"
#include "ompl_ddp/sim/simulator.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/progress.h"

namespace ompl_ddp::run {

namespace fs = std::filesystem;

namespace {

// The placed arm reaches the pose (IK from home) and touches no obstacle there.
bool armFitsAt(sim::Simulator& sim, const geometry::Pose& pose, const sim::IkOptions& ik_options) {
  const sim::IkResult ik = sim::solvePandaIk(pose, sim::pandaHomeConfiguration(), ik_options);
  if (!ik.converged) return false;
  sim.setState(ik.q);
  return sim.obstacleContacts() == 0;
}

}  // namespace

void validate(const ExperimentOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("ExperimentOptions: " + what); };
  if (o.scenes.empty()) bad("no scene given");
  if (o.planners.empty()) bad("no planner given");
  for (const auto& p : o.planners) {
    if (canonicalRunPlanner(p) != p) bad("planner \"" + p + "\" is not a canonical name (" + canonicalRunPlanner(p) + ")");
  }
  for (const auto& p : o.frame_planners) {
    if (std::find(o.planners.begin(), o.planners.end(), canonicalRunPlanner(p)) == o.planners.end())
      bad("frame planner \"" + p + "\" is not one of the planners run");
  }
  if (o.pairs < 1 || o.pairs > 1000) bad("pairs = " + std::to_string(o.pairs) + " must be in [1, 1000]");
  if (!std::isfinite(o.pair_clearance_m)) bad("pair_clearance_m must be finite");
  if (o.seeds < 1 || o.seeds > 1000) bad("seeds = " + std::to_string(o.seeds) + " must be in [1, 1000]");
  if (o.frames.count < 1 || o.frames.columns < 1) bad("frames need count and columns >= 1");
  validate(o.planner);
  validate(o.executor);
}

namespace {

std::vector<scene::Query> experimentPairs(const scene::Scene& scene, sim::Simulator& sim, const ExperimentOptions& o) {
  std::vector<scene::Query> pairs;
  for (const auto& q : scene.queries) {
    if (static_cast<int>(pairs.size()) == o.pairs) break;
    pairs.push_back(q);
  }
  const int missing = o.pairs - static_cast<int>(pairs.size());
  if (missing <= 0) return pairs;
  // crossingQueries draws from one seeded stream: its first k queries are the same for any
  // count >= k, so drawing extra and filtering keeps the pairs stable.
  const double clearance = o.pair_clearance_m >= 0.0 ? o.pair_clearance_m : o.planner.margin_m;
  const auto world = planner::withMargin(std::make_shared<const scene::CollisionWorld>(scene), clearance);
  for (int draw = 8 * missing; static_cast<int>(pairs.size()) < o.pairs; draw *= 2) {
    if (draw > 100000) throw std::runtime_error("scene '" + scene.name + "': too few crossing pairs the arm fits at");
    pairs.resize(o.pairs - missing);
    for (scene::Query q : sampling::crossingQueries(*world, draw, o.query_seed)) {
      const geometry::Pose start(q.start.position, o.executor.orientation);
      const geometry::Pose goal(q.goal.position, o.executor.orientation);
      if (!armFitsAt(sim, start, o.executor.reach.ik) || !armFitsAt(sim, goal, o.executor.reach.ik)) continue;
      q.name = "crossing" + std::to_string(pairs.size() - (o.pairs - missing));
      pairs.push_back(q);
      if (static_cast<int>(pairs.size()) == o.pairs) break;
    }
  }
  return pairs;
}

std::string describe(const model::DiffusionModel& m) {
  const model::ModelDescription d = model::describeModel(m);
  return util::format("`%s` (%s, K = %d, dim %d, %lld parameters, %lld training steps, file hash %s)", d.path.c_str(),
                      scene::toString(m.info().reward), d.diffusion_steps, d.base_dim, static_cast<long long>(d.parameters),
                      static_cast<long long>(d.train_steps), scene::formatHash(d.file_hash).c_str());
}

// What a scene's runs need: its sampler (null without models) and the planners that can run
// in it.
struct Prepared {
  std::shared_ptr<const sampling::DiffusionSampler> sampler;
  std::vector<std::string> planners;
};

// Loads the scene's models and draws its pairs; a planner that cannot run there is left out
// with a note in the scene.
Prepared prepareScene(const ExperimentOptions& options, const scene::Scene& scene, bool any_ddp, ExperimentScene& es) {
  Prepared p;
  if (any_ddp) {
    const std::string dir = (fs::path(options.models_root) / scene.name).string();
    try {
      sampling::ModelSet models = sampling::ModelSet::loadDirectory(dir, scene, options.device);
      if (models.dense) es.models.push_back(describe(*models.dense));
      if (models.sparse) es.models.push_back(describe(*models.sparse));
      p.sampler = std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(scene),
                                                                     std::move(models));
    } catch (const std::exception& e) {
      es.notes.push_back(std::string("no diffusion models: ") + e.what());
    }
  }
  for (const auto& planner : options.planners) {
    if (isDiffusionRunPlanner(planner)) {
      if (!p.sampler) {
        es.notes.push_back(planner + ": not run (no models)");
        continue;
      }
      try {
        p.sampler->models().forStrategy(sampling::strategyFromString(planner));
      } catch (const std::exception& e) {
        es.notes.push_back(planner + ": not run (" + e.what() + ")");
        continue;
      }
    }
    p.planners.push_back(planner);
  }
  sim::Simulator sim(scene, options.model);
  es.pairs = experimentPairs(scene, sim, options);
  return p;
}

// One run of the pair; a run that throws is kept as a run that stopped with its error.
ClosedLoopRun runPair(sim::Simulator& sim, const std::string& scene_name, const scene::Query& q, const std::string& planner,
                      const std::shared_ptr<const sampling::DiffusionSampler>& sampler, std::uint64_t seed,
                      const ExperimentOptions& options) {
  const sim::ExecutorOptions& eo = options.executor;
  ClosedLoopRun run;
  try {
    // Positions of the pair, orientation the experiments' fixed one at both ends.
    run = runClosedLoop(sim, planner, sampler, geometry::Pose(q.start.position, eo.orientation),
                        geometry::Pose(q.goal.position, eo.orientation), seed, options.planner, eo);
  } catch (const std::exception& e) {
    run = ClosedLoopRun{};
    run.scene = scene_name;
    run.planner = planner;
    run.start = q.start;
    run.goal = q.goal;
    run.seed = seed;
    run.error = e.what();
    run.result.stop_reason = sim::StopReason::Error;
  }
  run.query = q.name;
  return run;
}

bool filmed(const ExperimentOptions& options, const std::string& planner) {
  return std::any_of(options.frame_planners.begin(), options.frame_planners.end(),
                     [&](const std::string& f) { return canonicalRunPlanner(f) == planner; });
}

sim::FrameSheet filmRun(sim::Simulator& sim, const ClosedLoopRun& run, const std::string& planner, const std::string& query,
                        std::uint64_t seed, const sim::FrameOptions& frames) {
  sim::FrameSheet sheet = sim::renderRunFrames(sim, run.result, frames);
  sheet.scene = run.scene;
  sheet.planner = planner;
  sheet.query = query;
  sheet.seed = seed;
  return sheet;
}

}  // namespace

ExperimentResult runExperiment(const ExperimentOptions& options) {
  validate(options);
  const auto t0 = std::chrono::steady_clock::now();
  ExperimentResult out;
  out.options = options;
  std::vector<scene::Scene> scenes;
  for (const auto& name : options.scenes) scenes.push_back(scene::loadScene((fs::path(options.scene_dir) / (name + ".yaml")).string()));
  const bool any_ddp = std::any_of(options.planners.begin(), options.planners.end(), isDiffusionRunPlanner);
  std::vector<Prepared> prepared;
  std::int64_t total = 0;
  for (const scene::Scene& scene : scenes) {
    ExperimentScene es;
    es.scene = scene;
    prepared.push_back(prepareScene(options, scene, any_ddp, es));
    total += static_cast<std::int64_t>(es.pairs.size() * prepared.back().planners.size()) * options.seeds;
    out.scenes.push_back(std::move(es));
  }

  util::ProgressBar bar("experiment", total, "runs", options.progress);
  std::int64_t done = 0;
  for (std::size_t si = 0; si < out.scenes.size(); ++si) {
    const ExperimentScene& es = out.scenes[si];
    const Prepared& p = prepared[si];
    sim::Simulator sim(es.scene, options.model);
    for (std::size_t qi = 0; qi < es.pairs.size(); ++qi) {
      const scene::Query& q = es.pairs[qi];
      for (const auto& planner : p.planners) {
        for (int s = 0; s < options.seeds; ++s) {
          const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(s);
          const bool film = qi == 0 && s == 0 && filmed(options, planner);
          ClosedLoopRun run = runPair(sim, es.scene.name, q, planner, p.sampler, seed, options);
          if (film && !run.result.log.empty()) out.frames.push_back(filmRun(sim, run, planner, q.name, seed, options.frames));
          run.result.log.clear();
          run.result.log.shrink_to_fit();
          out.runs.push_back(std::move(run));
          const ClosedLoopRun& r = out.runs.back();
          bar.update(++done, es.scene.name + " " + q.name + " " + planner + " seed " + std::to_string(seed) + ": " +
                                 (r.error.empty() ? sim::toString(r.result.stop_reason) : "error"));
        }
      }
    }
  }
  bar.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ompl_ddp::run
