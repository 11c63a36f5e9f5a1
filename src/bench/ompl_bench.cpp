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

std::string logPathFor(const std::string& out, const std::string& query, std::size_t queries) {
  if (queries <= 1) return out;
  const fs::path p(out);
  const std::string ext = p.has_extension() ? p.extension().string() : ".log";
  return (p.parent_path() / (p.stem().string() + "." + query + ext)).string();
}

void checkOptions(const OmplBenchOptions& o) {
  if (!(o.time > 0) || !std::isfinite(o.time)) throw std::invalid_argument("time must be > 0 s, got " + std::to_string(o.time));
  if (o.runs < 1) throw std::invalid_argument("runs must be >= 1, got " + std::to_string(o.runs));
  if (o.out.empty()) throw std::invalid_argument("no output log file given");
  if (o.planners.empty()) throw std::invalid_argument("no planner given");
  for (const auto& p : o.planners) planner::parsePlannerList(p);  // each must be known
  sampling::validate(o.sampler);
  planner::validate(o.mix);
}

std::vector<scene::Query> benchQueries(const OmplBenchOptions& o, const scene::Scene& scene) {
  std::vector<scene::Query> queries;
  if (o.queries.empty()) {
    queries = scene.queries;
  } else {
    for (const auto& name : o.queries) queries.push_back(scene.query(name));
  }
  if (queries.empty()) throw std::invalid_argument(o.scene_file + ": the scene has no queries to benchmark");
  return queries;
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

// The record of the run that has just ended, whose metrics are also added to the run's entry
// in the benchmark log.
RunRecord recordRun(og::SimpleSetup& ss, const std::string& planner_name, const std::string& query,
                    std::vector<std::pair<double, double>> cost_trace, const Eigen::Quaterniond& orientation,
                    const ob::OptimizationObjectivePtr& objective, ompl::tools::Benchmark::RunProperties& run) {
  RunRecord r;
  r.query = query;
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
  if (!r.solved) return r;
  og::PathGeometric& path = ss.getSolutionPath();
  // Planners that report no intermediate solutions (RRT, RRTConnect, PRM) stop at their first
  // one: the run time is the time to it.
  r.first_solution = r.cost_trace.empty() ? r.time : r.cost_trace.front().first;
  const geometry::Path poses = planner::toPath(path, orientation);
  r.length = geometry::pathLength(poses);
  r.path = poses;
  r.smoothness = geometry::smoothness(poses);
  r.min_clearance = pathClearance(path);
  r.final_cost = path.cost(objective).value();
  run["first solution time REAL"] = ompl::toString(r.first_solution);
  run["translational length REAL"] = ompl::toString(r.length);
  run["min clearance REAL"] = ompl::toString(r.min_clearance);
  run["path smoothness REAL"] = ompl::toString(r.smoothness);
  run["final cost REAL"] = ompl::toString(r.final_cost);
  return r;
}

// What stays the same over the queries of one benchmark.
struct BenchSetup {
  const OmplBenchOptions& options;
  const scene::Scene& scene;
  const planner::PlannerModels& models;
  og::SimpleSetup& ss;
  std::shared_ptr<ob::PathLengthOptimizationObjective> objective;
};

// Every planner's runs on one query, appended to result.runs; returns the log file written.
std::string benchmarkQuery(const BenchSetup& setup, const scene::Query& q, std::size_t query_count, OmplBenchResult& result) {
  const OmplBenchOptions& o = setup.options;
  const scene::Scene& scene = setup.scene;
  og::SimpleSetup& ss = setup.ss;
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  const auto& objective = setup.objective;
  ob::ScopedState<> start(si), goal(si);
  planner::setStatePose(*si->getStateSpace(), q.start, start.get());
  planner::setStatePose(*si->getStateSpace(), q.goal, goal.get());
  ss.clear();
  ss.setStartAndGoalStates(start, goal);
  ss.setup();

  ompl::tools::Benchmark b(ss, scene.name + "-" + q.name);
  b.addExperimentParameter("scene", "VARCHAR(128)", scene.name);
  b.addExperimentParameter("query", "VARCHAR(128)", q.name);
  b.addExperimentParameter("models", "VARCHAR(1024)", o.model_dir.empty() ? "none" : o.model_dir);
  b.addExperimentParameter("space", "VARCHAR(16)", o.position_only ? "R3" : "SE3");
  b.addExperimentParameter("anytime", "BOOLEAN", o.anytime ? "1" : "0");
  for (const auto& name : o.planners) b.addPlanner(planner::makePlanner(name, si, setup.models));

  CostTrace trace;
  ss.getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) { trace.add(cost.value()); });
  b.setPlannerSwitchEvent([&](const ob::PlannerPtr& p) {
    const bool anytime = o.anytime && planner::isAnytime(p->getName());
    // Threshold 0 is never met by a path length: optimise for the whole budget. An
    // infinite one is met by any path: stop at the first solution (PRM's own default).
    objective->setCostThreshold(anytime ? ob::Cost(0.0) : objective->infiniteCost());
    if (o.progress) {
      std::fprintf(stderr, "bench %s %s: %s, %d runs of %g s\n", scene.name.c_str(), q.name.c_str(), p->getName().c_str(),
                   o.runs, o.time);
    }
  });
  b.setPreRunEvent([&](const ob::PlannerPtr&) { trace.restart(); });
  b.setPostRunEvent([&](const ob::PlannerPtr& p, ompl::tools::Benchmark::RunProperties& run) {
    result.runs.push_back(recordRun(ss, p->getName(), q.name, trace.points(), scene.default_orientation, objective, run));
  });

  // No simplification: the table describes each planner's own path.
  ompl::tools::Benchmark::Request request(o.time, 4096.0, static_cast<unsigned>(o.runs), 0.05, false, false, false);
  b.benchmark(request);
  const std::string log = logPathFor(o.out, q.name, query_count);
  if (fs::path(log).has_parent_path()) fs::create_directories(fs::path(log).parent_path());
  if (!b.saveResultsToFile(log.c_str())) throw std::runtime_error(log + ": could not write the benchmark log");
  ss.getProblemDefinition()->setIntermediateSolutionCallback({});
  return log;
}

}  // namespace

OmplBenchResult runOmplBenchmark(const OmplBenchOptions& o) {
  checkOptions(o);
  const scene::Scene scene = scene::loadScene(o.scene_file);
  const std::vector<scene::Query> queries = benchQueries(o, scene);
  const auto world = std::make_shared<const scene::CollisionWorld>(scene);
  const planner::PlannerModels models{loadSampler(o, scene, world), o.sampler, o.seed_strategy, o.mix};

  og::SimpleSetup ss(o.position_only ? planner::makePositionSpace(scene) : planner::makeSE3Space(scene));
  planner::useScene(ss.getSpaceInformation(), world);
  // An explicit objective, shared by all planners: RRT* would otherwise store its default in
  // the problem definition and change how PRM, set up after it, terminates.
  const auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(ss.getSpaceInformation());
  ss.setOptimizationObjective(objective);

  OmplBenchResult result;
  result.scene = scene.name;
  result.planners = o.planners;
  result.time = o.time;
  result.runs_per_planner = o.runs;
  result.position_only = o.position_only;
  for (const auto& q : queries) result.queries.push_back(q.name);
  const BenchSetup setup{o, scene, models, ss, objective};
  for (const auto& q : queries) result.logs.push_back(benchmarkQuery(setup, q, queries.size(), result));
  return result;
}

nlohmann::json benchPathsJson(const OmplBenchResult& r) {
  nlohmann::json runs = nlohmann::json::array();
  std::map<std::pair<std::string, std::string>, int> index;
  for (const auto& run : r.runs) {
    nlohmann::json path = nlohmann::json::array();
    for (const auto& p : run.path) {
      path.push_back({p.position.x(), p.position.y(), p.position.z(), p.orientation.x(), p.orientation.y(),
                      p.orientation.z(), p.orientation.w()});
    }
    runs.push_back({{"query", run.query}, {"planner", run.planner}, {"run", index[{run.query, run.planner}]++},
                    {"solved", run.solved}, {"length", run.solved ? nlohmann::json(run.length) : nlohmann::json()},
                    {"path", path}});
  }
  return {{"scene", r.scene}, {"runs", runs}};
}

namespace {

// The reference cost of each query for the anytime comparison: the best any RRT* variant
// reached in any run.
std::map<std::string, double> bestAnytimeCosts(const OmplBenchResult& r) {
  std::map<std::string, double> best;
  for (const auto& run : r.runs) {
    if (!planner::isAnytime(run.planner) || !run.solved) continue;
    auto it = best.find(run.query);
    if (it == best.end() || run.final_cost < it->second) best[run.query] = run.final_cost;
  }
  return best;
}

// When a solved run's cost first came within 5 % of the query's best; infinity if never.
double timeToNearBest(const RunRecord& run, const std::map<std::string, double>& best) {
  double t = std::numeric_limits<double>::infinity();
  const auto it = best.find(run.query);
  if (it == best.end()) return t;
  for (const auto& [time, c] : run.cost_trace) {
    if (c <= 1.05 * it->second) {
      t = time;
      break;
    }
  }
  // A planner that reports no improvements holds its final path from its first solution on.
  if (std::isinf(t) && run.cost_trace.empty() && run.final_cost <= 1.05 * it->second) t = run.first_solution;
  return t;
}

// The summary row of planner p over all queries and runs.
std::string plannerRow(const OmplBenchResult& r, const std::string& p, const std::map<std::string, double>& best) {
  std::vector<double> first, length, clearance, smooth, cost, reach;
  int runs = 0, solved = 0, reached = 0, diffusion = 0, valid_diffusion = 0;
  for (const auto& run : r.runs) {
    if (run.planner != p) continue;
    ++runs;
    diffusion += run.diffusion_paths;
    valid_diffusion += run.valid_diffusion_paths;
    if (!run.solved) {
      reach.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    ++solved;
    first.push_back(run.first_solution);
    length.push_back(run.length);
    clearance.push_back(run.min_clearance);
    smooth.push_back(run.smoothness);
    cost.push_back(run.final_cost);
    const double t = timeToNearBest(run, best);
    if (std::isfinite(t)) ++reached;
    reach.push_back(t);
  }
  const bool anytime = planner::isAnytime(p);
  std::vector<double> reached_times;
  for (double t : reach) {
    if (std::isfinite(t)) reached_times.push_back(t);
  }
  std::ostringstream out;
  out << "| " << p << " | " << solved << "/" << runs << " | " << fmt(util::median(first), "%.3g") << " | " << fmt(util::median(length))
      << " | " << fmt(util::median(clearance), "%.4f") << " | " << fmt(util::median(smooth), "%.1f") << " | "
      << (anytime ? fmt(util::median(cost)) : "—") << " | "
      << (anytime ? std::to_string(reached) + "/" + std::to_string(runs) + ", " + fmt(util::median(reached_times), "%.3g")
                  : std::string("—"))
      << " | "
      << (diffusion > 0 ? std::to_string(valid_diffusion) + "/" + std::to_string(diffusion) : std::string("—")) << " |\n";
  return out.str();
}

// Solved runs per query: where each planner succeeds.
std::string solvedPerQueryTable(const OmplBenchResult& r) {
  std::ostringstream out;
  out << "\n| solved per query |";
  for (const auto& q : r.queries) out << " " << q << " |";
  out << "\n| --- |";
  for (std::size_t i = 0; i < r.queries.size(); ++i) out << " --- |";
  out << "\n";
  for (const auto& p : r.planners) {
    out << "| " << p << " |";
    for (const auto& q : r.queries) {
      int runs = 0, solved = 0;
      for (const auto& run : r.runs) {
        if (run.planner != p || run.query != q) continue;
        ++runs;
        solved += run.solved ? 1 : 0;
      }
      out << " " << solved << "/" << runs << " |";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace

std::string formatBenchTable(const OmplBenchResult& r) {
  const std::map<std::string, double> best = bestAnytimeCosts(r);
  std::ostringstream out;
  out << "scene " << r.scene << ": " << r.queries.size() << " queries (" << joined(r.queries) << "), " << r.runs_per_planner
      << " runs each, " << r.time << " s per run\n\n";
  out << "| planner | solved | time to first solution (s) | path length (m) | min clearance (m) | smoothness "
         "| cost at time limit | reached 5 % of best cost: runs, median time (s) | valid diffusion paths |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& p : r.planners) out << plannerRow(r, p, best);
  out << solvedPerQueryTable(r);
  out << "\nMedians over the solved runs; min clearance is the validity checker's signed distance along the path "
         "(every 5 mm); smoothness is geometry::smoothness (sum of squared second differences of the path resampled "
         "every 1 cm, over the squared step); cost = the path length RRT* optimises ("
      << (r.position_only ? "translation" : "SE(3): translation + rotation angle")
      << "). \"Reached 5 %\": runs whose cost came within 5 % of the best cost any RRT* variant reached on "
         "that query, and the median time at which they first did. \"Valid diffusion paths\": sampled diffusion "
         "paths that the validity checker and motion validator accept all the way to the goal, over all runs.\n";
  return out.str();
}

}  // namespace ompl_ddp::bench
