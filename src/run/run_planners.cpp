#include "ompl_ddp/run/run_planners.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/sampling/option_table.h"
#include "ompl_ddp/planner/state_space.h"

namespace ompl_ddp::run {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> strategyNames() {
  std::vector<std::string> out;
  for (auto s : sampling::allStrategies()) out.emplace_back(sampling::toString(s));
  return out;
}

// min_horizon below the sampler's horizon: later plans sample fewer states.
bool shrinksHorizon(const RunPlannerOptions& o) { return o.min_horizon > 0 && o.min_horizon < o.sampler.horizon; }

}  // namespace

std::vector<std::string> simplifiedNames() {
  std::vector<std::string> out;
  for (const auto& n : planner::classicPlannerNames()) out.push_back(planner::simplifiedName(n));
  return out;
}

std::vector<std::string> runPlannerNames() {
  std::vector<std::string> all = strategyNames();
  all.insert(all.end(), planner::classicPlannerNames().begin(), planner::classicPlannerNames().end());
  for (const auto& n : simplifiedNames()) all.push_back(n);
  return all;
}

std::string canonicalRunPlanner(const std::string& name) {
  std::string n = name;
  if (planner::isDdpPlanner(n)) n = n.substr(4);
  if (n.rfind("RRT*", 0) == 0) n = "RRTstar" + n.substr(4);
  const auto all = runPlannerNames();
  if (std::find(all.begin(), all.end(), n) == all.end())
    throw std::invalid_argument("unknown planner \"" + name + "\" (known: " + joined(all) + ")");
  return n;
}

std::vector<std::string> parseRunPlannerList(const std::string& list) {
  std::vector<std::string> out;
  auto add = [&out](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string item = list.substr(begin, end - begin);
    if (item == "ddp" || item == "all") {
      for (const auto& n : strategyNames()) add(n);
    }
    if (item == "classic" || item == "all") {
      for (const auto& n : planner::classicPlannerNames()) add(n);
    }
    if (item == "simplified" || item == "all") {
      for (const auto& n : simplifiedNames()) add(n);
    }
    if (item != "ddp" && item != "classic" && item != "simplified" && item != "all") add(canonicalRunPlanner(item));
    begin = end + 1;
  }
  return out;
}

bool isDiffusionRunPlanner(const std::string& name) {
  const auto strategies = strategyNames();
  return std::find(strategies.begin(), strategies.end(), name) != strategies.end();
}

bool isSimplifiedRunPlanner(const std::string& name) {
  const auto names = simplifiedNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

sampling::SamplerOptions loopSamplerOptions() { return sampling::samplerPreset("loop").options; }

void validate(const RunPlannerOptions& o) {
  sampling::validate(o.sampler);
  if (!(std::isfinite(o.classic_time_s) && o.classic_time_s > 0.0))
    throw std::invalid_argument("RunPlannerOptions: classic_time_s = " + std::to_string(o.classic_time_s) + " must be > 0");
  if (!(std::isfinite(o.margin_m) && o.margin_m >= 0.0))
    throw std::invalid_argument("RunPlannerOptions: margin_m = " + std::to_string(o.margin_m) + " must be >= 0");
  if (o.max_plans < 1)
    throw std::invalid_argument("RunPlannerOptions: max_plans = " + std::to_string(o.max_plans) + " must be >= 1");
  if (o.stall_plans < 0)
    throw std::invalid_argument("RunPlannerOptions: stall_plans = " + std::to_string(o.stall_plans) + " must be >= 0");
  if (!(std::isfinite(o.stall_distance_m) && o.stall_distance_m > 0.0))
    throw std::invalid_argument("RunPlannerOptions: stall_distance_m = " + std::to_string(o.stall_distance_m) +
                                " must be > 0");
  if (o.min_horizon < 0)
    throw std::invalid_argument("RunPlannerOptions: min_horizon = " + std::to_string(o.min_horizon) + " must be >= 0");
  if (shrinksHorizon(o)) {
    sampling::SamplerOptions shortest = o.sampler;
    shortest.horizon = o.min_horizon;
    try {
      sampling::validate(shortest);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("RunPlannerOptions: min_horizon = " + std::to_string(o.min_horizon) + ": " + e.what());
    }
  }
}

struct RunPlanner::Impl {
  std::string name;
  std::string classic;  // the OMPL planner of a classic name ("RRTConnect" for "RRTConnect-simplified")
  bool diffusion{false};
  bool simplified{false};
  scene::Scene scene;
  RunPlannerOptions options;
  RunPlannerStats stats;
  std::vector<Eigen::Vector3d> plan_origins;  // measured TCP of every plan
  double first_distance{0.0};                 // d_0 of min_horizon
  // DDP
  std::shared_ptr<const sampling::DiffusionSampler> sampler;
  // classic
  std::shared_ptr<const scene::CollisionWorld> world;  // the scene's, grown by the margin
  ob::SpaceInformationPtr si;
  std::shared_ptr<ob::OptimizationObjective> objective;
  ob::PlannerPtr prm;  // kept across plans when keep_prm_roadmap

  sim::PlanResponse planDiffusion(const sim::PlanRequest& request);
  sim::PlanResponse planClassic(const sim::PlanRequest& request);
  ob::PlannerPtr makeClassic() const;
  bool projectIntoFreeSpace(Eigen::Vector3d& p) const;
};

RunPlanner::RunPlanner(const std::string& name, const scene::Scene& scene,
                       std::shared_ptr<const sampling::DiffusionSampler> sampler, const RunPlannerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate(options);
  Impl& m = *impl_;
  m.name = canonicalRunPlanner(name);
  m.diffusion = isDiffusionRunPlanner(m.name);
  m.simplified = isSimplifiedRunPlanner(m.name);
  m.classic = m.simplified ? m.name.substr(0, m.name.size() - planner::simplifiedName("").size()) : m.name;
  m.options = options;
  m.options.sampler.margin = options.margin_m;
  m.scene = scene;
  if (m.diffusion) {
    if (!sampler) throw std::invalid_argument("planner " + m.name + " needs the diffusion models (no sampler given)");
    m.options.sampler.strategy = sampling::strategyFromString(m.name);
    sampler->models().forStrategy(m.options.sampler.strategy, m.options.sampler.distilled);  // throws naming the missing model
    if (sampler->world().scene().geometryHash() != scene.geometryHash())
      throw std::invalid_argument("planner " + m.name + ": the sampler's world is not scene '" + scene.name + "'");
    m.sampler = std::move(sampler);
    return;
  }
  const auto world = std::make_shared<const scene::CollisionWorld>(m.scene);
  m.world = planner::withMargin(world, options.margin_m);
  m.si = std::make_shared<ob::SpaceInformation>(planner::makePositionSpace(m.scene));
  planner::useScene(m.si, world, options.margin_m);
  m.si->setup();
  m.objective = std::make_shared<ob::PathLengthOptimizationObjective>(m.si);
  // Threshold 0 is never met by a path length: RRT* optimises for the whole budget. An
  // infinite one is met by any path: PRM stops at its first solution, as RRT and RRTConnect do.
  m.objective->setCostThreshold(m.classic == "RRTstar" ? ob::Cost(0.0) : m.objective->infiniteCost());
}

RunPlanner::~RunPlanner() = default;

const std::string& RunPlanner::name() const { return impl_->name; }
bool RunPlanner::isDiffusion() const { return impl_->diffusion; }
const RunPlannerStats& RunPlanner::stats() const { return impl_->stats; }

sim::PlanCallback RunPlanner::callback() {
  return [this](const sim::PlanRequest& request) { return plan(request); };
}

sim::PlanResponse RunPlanner::plan(const sim::PlanRequest& request) {
  Impl& m = *impl_;
  if (!m.stats.stalled && !m.stats.budget_exhausted) {
    m.stats.budget_exhausted = m.stats.plans >= m.options.max_plans;
    const int k = m.options.stall_plans;
    if (k > 0 && static_cast<int>(m.plan_origins.size()) >= k) {
      const Eigen::Vector3d& then = m.plan_origins[m.plan_origins.size() - static_cast<std::size_t>(k)];
      bool still = (request.from.position - then).norm() < m.options.stall_distance_m;
      for (std::size_t i = m.plan_origins.size() - static_cast<std::size_t>(k); still && i < m.plan_origins.size(); ++i)
        still = (m.plan_origins[i] - then).norm() < m.options.stall_distance_m;
      m.stats.stalled = still && !m.stats.budget_exhausted;
    }
  }
  if (m.stats.stalled || m.stats.budget_exhausted) {
    ++m.stats.refused_calls;
    sim::PlanResponse none;
    none.plan_time_ms = 0.0;
    return none;
  }
  m.plan_origins.push_back(request.from.position);
  sim::PlanResponse r = m.diffusion ? m.planDiffusion(request) : m.planClassic(request);
  ++m.stats.plans;
  if (r.path.empty()) ++m.stats.failed_plans;
  return r;
}

sim::PlanResponse RunPlanner::Impl::planDiffusion(const sim::PlanRequest& request) {
  sampling::SamplerOptions so = options.sampler;
  so.seed = options.sampler.seed * 1000 + static_cast<std::uint64_t>(stats.plans);
  if (shrinksHorizon(options)) {
    const double d = (request.goal.position - request.from.position).norm();
    if (stats.plans == 0) first_distance = d;
    if (first_distance > 0.0) {
      const long h = std::lround(options.sampler.horizon * d / first_distance);
      so.horizon = static_cast<int>(std::clamp<long>(h, options.min_horizon, options.sampler.horizon));
    }
  }
  const sampling::SampleResult s = sampler->sample(request.from, request.goal, so);
  sim::PlanResponse r;
  r.plan_time_ms = s.total_ms;
  r.time_indexed = true;
  if (s.best < 0) return r;
  if (s.metrics[static_cast<std::size_t>(s.best)].valid) ++stats.valid_plans;
  r.path = s.paths[static_cast<std::size_t>(s.best)];
  return r;
}

ob::PlannerPtr RunPlanner::Impl::makeClassic() const { return planner::makePlanner(classic, si); }

// The measured TCP may lie a little outside the workspace or, after a contact, inside an
// obstacle or within the margin; OMPL refuses such a start. Move it to the nearest point that
// is valid (clamped into the workspace, then out along the obstacle's surface normal to 2 mm
// beyond the margin).
bool RunPlanner::Impl::projectIntoFreeSpace(Eigen::Vector3d& p) const {
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-4);
  for (int attempt = 0; attempt < 4 && !world->isValid(p); ++attempt) {
    p = p.cwiseMax(scene.workspace_min + margin).cwiseMin(scene.workspace_max - margin);
    const scene::DistanceResult d = world->pointDistance(p);
    const double radius = world->scene().end_effector_radius;  // the scene's, grown by the margin
    if (d.distance > radius) continue;
    // Away from the surface: towards it from inside an obstacle, away from it outside (a point
    // within the margin).
    Eigen::Vector3d out = d.distance < 0 ? Eigen::Vector3d(d.nearest_point - p) : Eigen::Vector3d(p - d.nearest_point);
    if (out.norm() < 1e-9) out = Eigen::Vector3d::UnitZ();  // on the surface: up
    p = d.nearest_point + (radius + 2e-3) * out.normalized();
  }
  return world->isValid(p);
}

sim::PlanResponse RunPlanner::Impl::planClassic(const sim::PlanRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::PlanResponse r;
  r.time_indexed = false;
  Eigen::Vector3d from = request.from.position;
  const bool projected = !world->isValid(from);
  if (projected) {
    ++stats.projected_starts;
    if (!projectIntoFreeSpace(from)) {
      r.plan_time_ms = msSince(t0);
      return r;
    }
  }
  const ob::StateSpace& space = *si->getStateSpace();
  ob::ScopedState<> start(si), goal(si);
  planner::setStatePose(space, geometry::Pose(from), start.get());
  planner::setStatePose(space, geometry::Pose(request.goal.position), goal.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr p;
  if (classic == "PRM" && options.keep_prm_roadmap) {
    if (!prm) prm = makeClassic();
    p = prm;
  } else {
    p = makeClassic();
  }
  p->setProblemDefinition(pdef);  // PRM: clears the query, keeps the roadmap
  if (!p->isSetup()) p->setup();
  const ob::PlannerStatus status = p->solve(ob::timedPlannerTerminationCondition(options.classic_time_s));
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    r.plan_time_ms = msSince(t0);
    return r;
  }
  auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  if (simplified) planner::simplifyPath(path, options.simplifier, pdef->getGoal(), objective);
  ++stats.valid_plans;
  if (projected) r.path.emplace_back(request.from.position);
  for (const geometry::Pose& pose : planner::toPath(path)) r.path.push_back(pose);
  // Planned in position space: the hand turns from the measured orientation to the goal's in
  // proportion to the distance travelled.
  geometry::orientByProgress(r.path, request.from.orientation, request.goal.orientation);
  r.plan_time_ms = msSince(t0);
  return r;
}

}  // namespace ompl_ddp::run
