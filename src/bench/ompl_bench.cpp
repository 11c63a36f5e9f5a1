#include "ompl_ddp/bench/ompl_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/String.h>

#include "ompl_ddp/planner/scene_validity.h"
#include "ompl_ddp/planner/state_space.h"
#include "ompl_ddp/sampling/quality.h"
#include "ompl_ddp/scene/shortest_path.h"
#include "ompl_ddp/util/format.h"
#include "ompl_ddp/util/statistics.h"

namespace ompl_ddp::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The validity checker's clearance along the path, every `step` metres of translation.
double pathClearance(const og::PathGeometric& path, double step = 0.005) {
  const ob::SpaceInformationPtr& si = path.getSpaceInformation();
  const ob::StateValidityCheckerPtr& checker = si->getStateValidityChecker();
  const ob::StateSpace& space = *si->getStateSpace();
  double lowest = std::numeric_limits<double>::infinity();
  if (path.getStateCount() == 0) return kNaN;
  ob::State* work = si->allocState();
  lowest = checker->clearance(path.getState(0));
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const ob::State* a = path.getState(i - 1);
    const ob::State* b = path.getState(i);
    const double length = (planner::statePosition(space, b) - planner::statePosition(space, a)).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 1; k <= pieces; ++k) {
      space.interpolate(a, b, static_cast<double>(k) / pieces, work);
      lowest = std::min(lowest, checker->clearance(work));
    }
  }
  si->freeState(work);
  return lowest;
}

// A table cell: "—" for a missing value.
std::string fmt(double v, const char* format = "%.3f") {
  if (std::isnan(v)) return "—";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return util::format(format, v);
}

void checkOptions(const OmplBenchOptions& o) {
  if (!(o.time > 0) || !std::isfinite(o.time)) throw std::invalid_argument("time must be > 0 s, got " + std::to_string(o.time));
  if (o.runs < 1) throw std::invalid_argument("runs must be >= 1, got " + std::to_string(o.runs));
  if (!(std::isfinite(o.margin) && o.margin >= 0.0)) throw std::invalid_argument("margin must be >= 0 m, got " + util::format("%g", o.margin));
  if (o.crossing_queries < 0 || o.crossing_queries > 10000)
    throw std::invalid_argument("crossing queries must be in [0, 10000], got " + std::to_string(o.crossing_queries));
  if (o.crossing_queries > 0 && !o.queries.empty())
    throw std::invalid_argument("named queries and crossing queries exclude each other");
  if (o.out.empty()) throw std::invalid_argument("no output log file given");
  if (o.planners.empty()) throw std::invalid_argument("no planner given");
  for (const auto& p : o.planners) planner::parsePlannerList(p);  // each must be known
  sampling::validate(o.sampler);
  planner::validate(o.mix);
  o.clearance.validate();
}

// The scene's queries (all, or those named), or crossing queries drawn in the world of the
// margin, so that their start and goal keep it.
std::vector<scene::Query> benchQueries(const OmplBenchOptions& o, const std::shared_ptr<const scene::CollisionWorld>& world) {
  const scene::Scene& scene = world->scene();
  if (o.crossing_queries > 0) {
    return sampling::crossingQueries(*planner::withMargin(world, o.margin), o.crossing_queries, o.query_seed, o.vary_orientation);
  }
  std::vector<scene::Query> queries;
  if (o.queries.empty()) {
    queries = scene.queries;
  } else {
    for (const auto& name : o.queries) queries.push_back(scene.query(name));
  }
  if (queries.empty()) throw std::invalid_argument(o.scene_file + ": the scene has no queries to benchmark");
  return queries;
}

// Each query's shortest collision-free path for the scene's own end effector (no margin),
// the reference of the length ratios; NaN where there is none.
std::vector<double> shortestLengths(const scene::CollisionWorld& world, const std::vector<scene::Query>& queries) {
  std::vector<double> out;
  for (const auto& q : queries) {
    const auto length = scene::shortestPathLength(world, q.start.position, q.goal.position);
    out.push_back(length ? *length : kNaN);
  }
  return out;
}

// Null when no planner needs the models. Every DDP strategy asked for is looked up now, so
// that a missing model fails before the first run.
std::shared_ptr<const sampling::DiffusionSampler> loadSampler(const OmplBenchOptions& o, const scene::Scene& scene,
                                                              const std::shared_ptr<const scene::CollisionWorld>& world) {
  if (!std::any_of(o.planners.begin(), o.planners.end(), planner::needsModels)) return nullptr;
  if (o.model_dir.empty()) throw std::invalid_argument("the DDP and seeded planners need a model directory");
  auto sampler = std::make_shared<const sampling::DiffusionSampler>(world, sampling::ModelSet::loadDirectory(o.model_dir, scene, o.device));
  for (const auto& p : o.planners) {
    if (planner::isDdpPlanner(p)) sampler->models().forStrategy(planner::ddpStrategy(p));
  }
  return sampler;
}

// The cost of each solution a planner reported during the current run (RRT*, the seeded RRT*
// and DDP report them), with the seconds since the run started. The planners may report from
// their own threads.
class CostTrace {
public:
  void restart() {
    std::lock_guard<std::mutex> lock(mutex_);
    points_.clear();
    t0_ = std::chrono::steady_clock::now();
  }
  void add(double cost) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::lock_guard<std::mutex> lock(mutex_);
    points_.emplace_back(t, cost);
  }
  std::vector<std::pair<double, double>> points() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return points_;
  }

private:
  mutable std::mutex mutex_;
  std::vector<std::pair<double, double>> points_;
  std::chrono::steady_clock::time_point t0_;
};

// The figures of one solution path; `valid` by the problem's checkers (which hold the margin).
PathFigures pathFigures(const og::PathGeometric& path, const Eigen::Quaterniond& orientation,
                        const ob::OptimizationObjectivePtr& objective) {
  PathFigures f;
  f.path = planner::toPath(path, orientation);
  f.length = geometry::pathLength(f.path);
  f.smoothness = geometry::smoothness(f.path);
  f.min_clearance = pathClearance(path);
  f.cost = path.cost(objective).value();
  f.valid = path.check();
  return f;
}

double ratio(double length, double shortest) { return std::isfinite(shortest) && shortest > 0 ? length / shortest : kNaN; }

// The simplified copy of the run's path, its figures in the log under OMPL's names for them
// (what Benchmark records when it simplifies) and ours.
void recordSimplified(og::SimpleSetup& ss, const OmplBenchOptions& o, const Eigen::Quaterniond& orientation,
                      const ob::OptimizationObjectivePtr& objective, RunRecord& r, ompl::tools::Benchmark::RunProperties& run) {
  og::PathGeometric path(ss.getSolutionPath());
  r.simplify_time = planner::simplifyPath(path, o.simplifier, ss.getProblemDefinition()->getGoal(), objective);
  r.simplified = pathFigures(path, orientation, objective);
  run["simplification time REAL"] = ompl::toString(r.simplify_time);
  run["simplified solution length REAL"] = ompl::toString(path.length());
  run["simplified solution smoothness REAL"] = ompl::toString(path.smoothness());
  run["simplified solution clearance REAL"] = ompl::toString(path.clearance());
  run["simplified solution segments INTEGER"] = std::to_string(path.getStateCount() - 1);
  run["simplified correct solution BOOLEAN"] = r.simplified.valid ? "1" : "0";
  run["simplified translational length REAL"] = ompl::toString(r.simplified.length);
  run["simplified min clearance REAL"] = ompl::toString(r.simplified.min_clearance);
  run["simplified path smoothness REAL"] = ompl::toString(r.simplified.smoothness);
  run["simplified length ratio REAL"] = ompl::toString(ratio(r.simplified.length, r.shortest));
  run["simplified cost REAL"] = ompl::toString(r.simplified.cost);
  run["time with simplification REAL"] = ompl::toString(r.time + r.simplify_time);
}

// What stays the same over the runs of one benchmark.
struct BenchSetup {
  const OmplBenchOptions& options;
  const scene::Scene& scene;
  const std::vector<scene::Query>& queries;
  const std::vector<double>& shortest;
  og::SimpleSetup& ss;
  ob::OptimizationObjectivePtr objective;
};

// The record of the run that has just ended, whose metrics are also added to the run's entry
// in the benchmark log.
RunRecord recordRun(const BenchSetup& setup, const std::string& planner_name, int query,
                    std::vector<std::pair<double, double>> cost_trace, ompl::tools::Benchmark::RunProperties& run) {
  og::SimpleSetup& ss = setup.ss;
  const Eigen::Quaterniond& orientation = setup.scene.default_orientation;
  RunRecord r;
  r.query_index = query;
  r.query = setup.queries[static_cast<std::size_t>(query)].name;
  r.shortest = setup.shortest[static_cast<std::size_t>(query)];
  r.planner = planner_name;
  r.time = std::stod(run["time REAL"]);
  r.solved = ss.haveExactSolutionPath();
  r.cost_trace = std::move(cost_trace);
  const auto count = [&run](const char* key) {
    const auto it = run.find(key);
    return it == run.end() || it->second.empty() ? 0 : std::stoi(it->second);
  };
  r.diffusion_paths = count("samples INTEGER");
  r.valid_diffusion_paths = count("valid samples INTEGER");
  run["query INTEGER"] = std::to_string(query);
  run["shortest path length REAL"] = ompl::toString(r.shortest);
  if (!r.solved) return r;
  // Planners that report no intermediate solutions (RRT, RRTConnect, PRM) stop at their first
  // one: the run time is the time to it.
  r.first_solution = r.cost_trace.empty() ? r.time : r.cost_trace.front().first;
  r.raw = pathFigures(ss.getSolutionPath(), orientation, setup.objective);
  run["first solution time REAL"] = ompl::toString(r.first_solution);
  run["translational length REAL"] = ompl::toString(r.raw.length);
  run["min clearance REAL"] = ompl::toString(r.raw.min_clearance);
  run["path smoothness REAL"] = ompl::toString(r.raw.smoothness);
  run["final cost REAL"] = ompl::toString(r.raw.cost);
  run["length ratio REAL"] = ompl::toString(ratio(r.raw.length, r.shortest));
  recordSimplified(ss, setup.options, orientation, setup.objective, r, run);
  return r;
}

// Sets the problem's start and goal to query q (between runs: every planner reads them when it solves).
void setQuery(og::SimpleSetup& ss, const scene::Query& q) {
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ob::ScopedState<> start(si), goal(si);
  planner::setStatePose(*si->getStateSpace(), q.start, start.get());
  planner::setStatePose(*si->getStateSpace(), q.goal, goal.get());
  ss.setStartAndGoalStates(start, goal);
}

void addExperimentParameters(ompl::tools::Benchmark& b, const OmplBenchOptions& o, const scene::Scene& scene,
                             const std::vector<scene::Query>& queries) {
  std::vector<std::string> names;
  for (const auto& q : queries) names.push_back(q.name);
  b.addExperimentParameter("scene", "VARCHAR(128)", scene.name);
  b.addExperimentParameter("queries", "VARCHAR(65536)", joined(names));
  b.addExperimentParameter("crossing", "BOOLEAN", o.crossing_queries > 0 ? "1" : "0");
  b.addExperimentParameter("query_seed", "INTEGER", o.crossing_queries > 0 ? std::to_string(o.query_seed) : "0");
  b.addExperimentParameter("models", "VARCHAR(1024)", o.model_dir.empty() ? "none" : o.model_dir);
  b.addExperimentParameter("space", "VARCHAR(16)", o.position_only ? "R3" : "SE3");
  b.addExperimentParameter("anytime", "BOOLEAN", o.anytime ? "1" : "0");
  b.addExperimentParameter("margin", "REAL", ompl::toString(o.margin));
  b.addExperimentParameter("simplifier", "VARCHAR(16)", planner::toString(o.simplifier));
  b.addExperimentParameter("objective", "VARCHAR(16)", planner::toString(o.objective));
  b.addExperimentParameter("clearance_weight", "REAL", ompl::toString(o.objective == planner::Objective::Clearance ? o.clearance.weight : 0.0));
  b.addExperimentParameter("clearance_reference", "REAL", ompl::toString(o.clearance.reference));
}

// Every planner's runs on every query, one experiment, appended to result.runs. Benchmark runs
// each planner runs x queries times; run j solves query j / runs.
void benchmarkScene(const BenchSetup& setup, const planner::PlannerModels& models, OmplBenchResult& result) {
  const OmplBenchOptions& o = setup.options;
  const scene::Scene& scene = setup.scene;
  og::SimpleSetup& ss = setup.ss;
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  const auto& objective = setup.objective;
  ss.clear();
  setQuery(ss, setup.queries.front());
  ss.setup();

  ompl::tools::Benchmark b(ss, scene.name);
  addExperimentParameters(b, o, scene, setup.queries);
  for (const auto& name : o.planners) b.addPlanner(planner::makePlanner(name, si, models));

  CostTrace trace;
  int run_index = 0;
  const auto queryOf = [&] { return run_index / o.runs; };
  ss.getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) { trace.add(cost.value()); });
  b.setPlannerSwitchEvent([&](const ob::PlannerPtr& p) {
    run_index = 0;
    const bool anytime = o.anytime && planner::isAnytime(p->getName());
    // Threshold 0 is never met by a path length: optimise for the whole budget. An
    // infinite one is met by any path: stop at the first solution (PRM's own default).
    objective->setCostThreshold(anytime ? ob::Cost(0.0) : objective->infiniteCost());
    if (o.progress) {
      std::fprintf(stderr, "bench %s: %s, %zu queries x %d runs of %g s\n", scene.name.c_str(), p->getName().c_str(),
                   setup.queries.size(), o.runs, o.time);
    }
  });
  b.setPreRunEvent([&](const ob::PlannerPtr&) {
    setQuery(ss, setup.queries[static_cast<std::size_t>(queryOf())]);
    trace.restart();
  });
  b.setPostRunEvent([&](const ob::PlannerPtr& p, ompl::tools::Benchmark::RunProperties& run) {
    result.runs.push_back(recordRun(setup, p->getName(), queryOf(), trace.points(), run));
    ++run_index;
  });

  // Benchmark's own simplification is off: recordRun simplifies a copy, so that the log and
  // the table carry the raw path and the simplified one.
  const auto runs = static_cast<unsigned>(o.runs) * static_cast<unsigned>(setup.queries.size());
  ompl::tools::Benchmark::Request request(o.time, 4096.0, runs, 0.05, false, false, false);
  b.benchmark(request);
  if (fs::path(o.out).has_parent_path()) fs::create_directories(fs::path(o.out).parent_path());
  if (!b.saveResultsToFile(o.out.c_str())) throw std::runtime_error(o.out + ": could not write the benchmark log");
  ss.getProblemDefinition()->setIntermediateSolutionCallback({});
  result.log = o.out;
}

}  // namespace

OmplBenchResult runOmplBenchmark(const OmplBenchOptions& o) {
  checkOptions(o);
  const scene::Scene scene = scene::loadScene(o.scene_file);
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  const std::vector<scene::Query> queries = benchQueries(o, world);
  sampling::SamplerOptions sampler = o.sampler;
  sampler.margin = o.margin;
  const planner::PlannerModels models{loadSampler(o, scene, world), sampler, o.seed_strategy, o.mix};

  og::SimpleSetup ss(o.position_only ? planner::makePositionSpace(scene) : planner::makeSE3Space(scene));
  planner::useScene(ss.getSpaceInformation(), world, o.margin);
  // An explicit objective, shared by all planners: RRT* would otherwise store its default in
  // the problem definition and change how PRM, set up after it, terminates.
  const ob::OptimizationObjectivePtr objective = planner::makeObjective(ss.getSpaceInformation(), o.objective, o.clearance);
  ss.setOptimizationObjective(objective);

  OmplBenchResult result;
  result.scene = scene.name;
  result.objective = objective->getDescription();
  result.planners = o.planners;
  result.time = o.time;
  result.runs_per_planner = o.runs;
  result.position_only = o.position_only;
  result.margin = o.margin;
  result.simplifier = o.simplifier;
  result.crossing_queries = o.crossing_queries;
  result.query_seed = o.query_seed;
  result.vary_orientation = o.vary_orientation;
  for (const auto& q : queries) result.queries.push_back(q.name);
  result.shortest = shortestLengths(*world, queries);
  const BenchSetup setup{o, scene, queries, result.shortest, ss, objective};
  benchmarkScene(setup, models, result);
  return result;
}

namespace {

nlohmann::json posesJson(const geometry::Path& poses) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : poses) {
    path.push_back({p.position.x(), p.position.y(), p.position.z(), p.orientation.x(), p.orientation.y(), p.orientation.z(),
                    p.orientation.w()});
  }
  return path;
}

}  // namespace

nlohmann::json benchPathsJson(const OmplBenchResult& r) {
  nlohmann::json runs = nlohmann::json::array();
  std::map<std::pair<std::string, std::string>, int> index;
  const auto add = [&](const RunRecord& run, const std::string& planner, const PathFigures& f) {
    runs.push_back({{"query", run.query}, {"planner", planner}, {"run", index[{run.query, planner}]++},
                    {"solved", run.solved}, {"length", run.solved ? nlohmann::json(f.length) : nlohmann::json()},
                    {"path", posesJson(f.path)}});
  };
  for (const auto& run : r.runs) add(run, run.planner, run.raw);
  for (const auto& run : r.runs) add(run, planner::simplifiedName(run.planner), run.simplified);
  return {{"scene", r.scene}, {"runs", runs}};
}

namespace {

// The reference cost of each query for the anytime comparison: the best any anytime planner
// (RRT*, Informed RRT*, BIT*, seeded or not) reached in any run.
std::map<int, double> bestAnytimeCosts(const OmplBenchResult& r) {
  std::map<int, double> best;
  for (const auto& run : r.runs) {
    if (!planner::isAnytime(run.planner) || !run.solved) continue;
    auto it = best.find(run.query_index);
    if (it == best.end() || run.raw.cost < it->second) best[run.query_index] = run.raw.cost;
  }
  return best;
}

// When a solved run's cost first came within 5 % of the query's best; infinity if never.
double timeToNearBest(const RunRecord& run, const std::map<int, double>& best) {
  double t = std::numeric_limits<double>::infinity();
  const auto it = best.find(run.query_index);
  if (it == best.end()) return t;
  for (const auto& [time, c] : run.cost_trace) {
    if (c <= 1.05 * it->second) {
      t = time;
      break;
    }
  }
  // A planner that reports no improvements holds its final path from its first solution on.
  if (std::isinf(t) && run.cost_trace.empty() && run.raw.cost <= 1.05 * it->second) t = run.first_solution;
  return t;
}

// The medians of a row: over the solved runs of one planner, of its raw or its simplified paths.
struct RowFigures {
  int runs{0}, solved{0}, reached{0}, diffusion{0}, valid_diffusion{0};
  std::vector<double> first, ready, ratio, length, clearance, smooth, cost, reached_times;
};

RowFigures rowFigures(const OmplBenchResult& r, const std::string& p, bool simplified, const std::map<int, double>& best) {
  RowFigures f;
  for (const auto& run : r.runs) {
    if (run.planner != p) continue;
    ++f.runs;
    f.diffusion += run.diffusion_paths;
    f.valid_diffusion += run.valid_diffusion_paths;
    if (!run.solved) continue;
    ++f.solved;
    const PathFigures& path = simplified ? run.simplified : run.raw;
    f.first.push_back(run.first_solution);
    f.ready.push_back(simplified ? run.time + run.simplify_time : run.time);
    f.ratio.push_back(ratio(path.length, run.shortest));
    f.length.push_back(path.length);
    f.clearance.push_back(path.min_clearance);
    f.smooth.push_back(path.smoothness);
    f.cost.push_back(path.cost);
    const double t = timeToNearBest(run, best);
    if (std::isfinite(t)) {
      ++f.reached;
      f.reached_times.push_back(t);
    }
  }
  return f;
}

// The summary row of planner p's raw or simplified paths over all queries and runs.
std::string plannerRow(const OmplBenchResult& r, const std::string& p, bool simplified, const std::map<int, double>& best) {
  const RowFigures f = rowFigures(r, p, simplified, best);
  const bool anytime = planner::isAnytime(p);
  std::ostringstream out;
  out << "| " << (simplified ? planner::simplifiedName(p) : p) << " | " << f.solved << "/" << f.runs << " | "
      << (simplified ? "—" : fmt(util::median(f.first), "%.3g")) << " | " << fmt(util::median(f.ready), "%.3g") << " | "
      << fmt(util::median(f.ratio), "%.2f") << " | " << fmt(util::median(f.length)) << " | "
      << fmt(util::median(f.clearance), "%.4f") << " | " << fmt(util::median(f.smooth), "%.2f") << " | "
      << (anytime ? fmt(util::median(f.cost)) : "—") << " | "
      << (anytime && !simplified ? std::to_string(f.reached) + "/" + std::to_string(f.runs) + ", " +
                                       fmt(util::median(f.reached_times), "%.3g")
                                 : std::string("—"))
      << " | "
      << (f.diffusion > 0 && !simplified ? std::to_string(f.valid_diffusion) + "/" + std::to_string(f.diffusion)
                                         : std::string("—"))
      << " |\n";
  return out.str();
}

// Solved runs per query: where each planner succeeds (a table for a few named queries only;
// the log has every run's query).
std::string solvedPerQueryTable(const OmplBenchResult& r) {
  std::ostringstream out;
  out << "\n| solved per query |";
  for (const auto& q : r.queries) out << " " << q << " |";
  out << "\n| --- |";
  for (std::size_t i = 0; i < r.queries.size(); ++i) out << " --- |";
  out << "\n";
  for (const auto& p : r.planners) {
    out << "| " << p << " |";
    for (std::size_t q = 0; q < r.queries.size(); ++q) {
      int runs = 0, solved = 0;
      for (const auto& run : r.runs) {
        if (run.planner != p || run.query_index != static_cast<int>(q)) continue;
        ++runs;
        solved += run.solved ? 1 : 0;
      }
      out << " " << solved << "/" << runs << " |";
    }
    out << "\n";
  }
  return out.str();
}

std::string queriesText(const OmplBenchResult& r) {
  if (r.crossing_queries > 0) {
    return std::to_string(r.queries.size()) + " crossing queries (query seed " + std::to_string(r.query_seed) +
           (r.vary_orientation ? ", every second with random orientations" : "") + ")";
  }
  return std::to_string(r.queries.size()) + " queries (" + joined(r.queries) + ")";
}

}  // namespace

std::string formatBenchTable(const OmplBenchResult& r) {
  const std::map<int, double> best = bestAnytimeCosts(r);
  std::ostringstream out;
  out << "scene " << r.scene << ": " << queriesText(r) << ", " << r.runs_per_planner << " runs each, " << r.time
      << " s per run, margin " << util::format("%g", r.margin) << " m, simplifier " << planner::toString(r.simplifier) << "\n\n";
  out << "| planner | solved | first solution (s) | path ready (s) | length ÷ shortest | path length (m) | min clearance (m) "
         "| smoothness | cost at time limit | reached 5 % of best cost: runs, median time (s) | valid diffusion paths |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& p : r.planners) {
    out << plannerRow(r, p, false, best);
    out << plannerRow(r, p, true, best);
  }
  if (r.crossing_queries == 0 && r.queries.size() <= 8) out << solvedPerQueryTable(r);
  out << "\nMedians over the solved runs. A planner's row is its paths as it returned them; its -simplified row the "
         "same runs' paths after OMPL's PathSimplifier ("
      << (r.simplifier == planner::Simplifier::Max ? "simplifyMax: shortcutting and B-spline smoothing"
                                                   : "shortcutting: reduceVertices, collapseCloseVertices, shortcutPath")
      << "). Every planner's validity checker and motion validator require " << util::format("%g", r.margin)
      << " m of clearance. *Path ready*: the run's time (RRT* runs for its whole budget), plus the simplification's in a "
         "-simplified row. *Length ÷ shortest*: translational length over the query's shortest collision-free path "
         "(grid search, the scene's own end effector, no margin). *Min clearance*: the validity checker's signed "
         "distance along the path (every 5 mm). *Smoothness*: geometry::smoothness (sum of squared second differences "
         "of the path resampled every 1 cm, over the squared step; about the sum of the squared turning angles, 0 for "
         "a straight line). *Cost*: of the problem's objective, which the anytime planners optimise ("
      << r.objective << "; distance "
      << (r.position_only ? "translation" : "SE(3): translation + rotation angle")
      << "). *Reached 5 %*: runs whose cost came within 5 % of the best cost any anytime planner (RRT*, Informed RRT*, BIT*, seeded or not) reached on that query, and "
         "the median time at which they first did. *Valid diffusion paths*: sampled diffusion paths that the validity "
         "checker and motion validator accept all the way to the goal, over all runs.\n";
  return out.str();
}

}  // namespace ompl_ddp::bench
