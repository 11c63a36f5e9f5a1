#include "ompl_ddp/planner/ddp_planner.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/String.h>

#include "ompl_ddp/planner/state_space.h"
#include "parameters.h"
#include "problem.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* kWho = "DdpPlanner";

void requireInt(const std::string& name, long long v, long long lo, long long hi) {
  if (v < lo || v > hi) {
    detail::badParameter(kWho, name, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::to_string(v));
  }
}

void requireReal(const std::string& name, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    detail::badParameter(kWho, name, "must be in [" + ompl::toString(lo) + ", " + ompl::toString(hi) + "]", ompl::toString(v));
  }
}

og::PathGeometric prefixOf(const ob::SpaceInformationPtr& si, const og::PathGeometric& path, std::size_t count) {
  og::PathGeometric out(si);
  for (std::size_t i = 0; i < count && i < path.getStateCount(); ++i) out.append(path.getState(i));
  return out;
}

}  // namespace

DdpPlanner::DdpPlanner(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "DDP"), best_approximate_distance_(kInf), best_cost_(kInf) {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  specs_.directed = true;
  specs_.canReportIntermediateSolutions = true;
  // Like OMPL's planners, draw the default seed from OMPL's generator, so that
  // ompl::RNG::setSeed() makes runs reproducible and two planners differ.
  ompl::RNG rng;
  options_.seed = static_cast<std::uint64_t>(rng.uniformInt(0, std::numeric_limits<int>::max()));
  declareParameters();
  addPlannerProgressProperty("batches INTEGER", [this] { return std::to_string(getBatchCount()); });
  addPlannerProgressProperty("valid samples INTEGER", [this] { return std::to_string(getValidSampleCount()); });
  addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(getBestCost()); });
}

DdpPlanner::DdpPlanner(const ob::SpaceInformationPtr& si, std::shared_ptr<const sampling::DiffusionSampler> sampler)
    : DdpPlanner(si) {
  setSampler(std::move(sampler));
}

DdpPlanner::DdpPlanner(const ob::SpaceInformationPtr& si, const std::string& model_dir, const scene::Scene& scene)
    : DdpPlanner(si) {
  scene_ = scene;
  setModelDirectory(model_dir);
}

DdpPlanner::~DdpPlanner() = default;

void DdpPlanner::declareParameters() {
  // Every parameter reads its own text (planner/parameters.h), so that setParams() refuses any
  // bad value with a message instead of throwing.
  using detail::declareTextParam;
  using detail::parseInteger;
  std::string strategies;
  for (auto s : sampling::allStrategies()) strategies += (strategies.empty() ? "" : ",") + std::string(sampling::toString(s));
  declareTextParam(params_, "strategy", [this](const std::string& v) { setStrategy(v); }, [this] { return getStrategy(); },
                   strategies);
  const auto integer = [this](const std::string& name, long long lo, long long hi, std::function<void(int)> set,
                              std::function<int()> get) {
    declareTextParam(params_, name, [name, lo, hi, set](const std::string& v) { set(static_cast<int>(parseInteger(kWho, name, v, lo, hi))); },
                     [get] { return std::to_string(get()); }, std::to_string(lo) + ":1:" + std::to_string(hi));
  };
  const auto real = [this](const std::string& name, double lo, double step, double hi, std::function<void(double)> set,
                           std::function<double()> get) {
    detail::declareRealParam(params_, kWho, name, lo, step, hi, std::move(set), std::move(get));
  };
  integer("horizon", 2, 4096, [this](int v) { setHorizon(v); }, [this] { return getHorizon(); });
  integer("samples", 1, 1024, [this](int v) { setSamples(v); }, [this] { return getSamples(); });
  integer("steps", 1, 100000, [this](int v) { setSteps(v); }, [this] { return getSteps(); });
  real("eta", 0.0, 0.1, 1.0, [this](double v) { setEta(v); }, [this] { return getEta(); });
  real("guidance_scale", 0.0, 0.1, 100.0, [this](double v) { setGuidanceScale(v); }, [this] { return getGuidanceScale(); });
  // A number, or "default" for the model's own condition.
  declareTextParam(params_, "return_condition", [this](const std::string& v) { setReturnConditionText(v); },
                   [this] { return getReturnConditionText(); }, "-1.5:0.001:0.5");
  integer("start_repeats", 1, 4095, [this](int v) { setStartRepeats(v); }, [this] { return getStartRepeats(); });
  integer("goal_repeats", 1, 4095, [this](int v) { setGoalRepeats(v); }, [this] { return getGoalRepeats(); });
  real("cost_weight_ee", 0.0, 0.0001, 1e6, [this](double v) { setCostWeightEndEffector(v); },
       [this] { return getCostWeightEndEffector(); });
  real("cost_weight_collision", 0.0, 0.0001, 1e6, [this](double v) { setCostWeightCollision(v); },
       [this] { return getCostWeightCollision(); });
  real("collision_margin", 0.0, 0.001, 1.0, [this](double v) { setCollisionMargin(v); }, [this] { return getCollisionMargin(); });
  integer("retime", 0, 1, [this](int v) { setRetime(v != 0); }, [this] { return getRetime() ? 1 : 0; });
  declareTextParam(params_, "seed", [this](const std::string& v) { setSeed(detail::parseUnsigned(kWho, "seed", v)); },
                   [this] { return std::to_string(getSeed()); }, "0:1:18446744073709551615");
  declareTextParam(params_, "max_batches",
                   [this](const std::string& v) { setMaxBatches(static_cast<unsigned int>(parseInteger(kWho, "max_batches", v, 0, 1000000))); },
                   [this] { return std::to_string(getMaxBatches()); }, "0:1:1000000");
  declareTextParam(params_, "model_dir", [this](const std::string& v) { setModelDirectory(v); },
                   [this] { return getModelDirectory(); });
  declareTextParam(params_, "scene_file", [this](const std::string& v) { setSceneFile(v); }, [this] { return getSceneFile(); });
}

// ---------------------------------------------------------------- parameters

void DdpPlanner::setStrategy(const std::string& name) {
  try {
    options_.strategy = sampling::strategyFromString(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("DdpPlanner: parameter 'strategy': ") + e.what());
  }
  rebuildPaths();
}

std::string DdpPlanner::getStrategy() const { return sampling::toString(options_.strategy); }

void DdpPlanner::setHorizon(int horizon) {
  requireInt("horizon", horizon, 2, 4096);
  options_.horizon = horizon;
  rebuildPaths();
}

void DdpPlanner::setSamples(int samples) {
  requireInt("samples", samples, 1, 1024);
  options_.samples = samples;
  rebuildPaths();
}

void DdpPlanner::setSteps(int steps) {
  requireInt("steps", steps, 1, 100000);
  options_.steps = steps;
  rebuildPaths();
}

void DdpPlanner::setEta(double eta) {
  requireReal("eta", eta, 0.0, 1.0);
  options_.eta = eta;
  rebuildPaths();
}

void DdpPlanner::setGuidanceScale(double w) {
  requireReal("guidance_scale", w, 0.0, 100.0);
  options_.guidance_scale = w;
  rebuildPaths();
}

void DdpPlanner::setReturnCondition(double c) {
  if (std::isnan(c)) {
    options_.return_condition.reset();
  } else {
    requireReal("return_condition", c, -1.5, 0.5);
    options_.return_condition = c;
  }
  rebuildPaths();
}

void DdpPlanner::setReturnConditionText(const std::string& text) {
  if (text.empty() || text == "default" || text == "nan") {
    setReturnCondition(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  std::size_t used = 0;
  double c = 0;
  try {
    c = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) detail::badParameter(kWho, "return_condition", "must be a number or \"default\"", "\"" + text + "\"");
  setReturnCondition(c);
}

std::string DdpPlanner::getReturnConditionText() const {
  return options_.return_condition ? ompl::toString(*options_.return_condition) : "default";
}

double DdpPlanner::getReturnCondition() const {
  return options_.return_condition.value_or(std::numeric_limits<double>::quiet_NaN());
}

void DdpPlanner::setStartRepeats(int repeats) {
  requireInt("start_repeats", repeats, 1, 4095);
  options_.start_repeats = repeats;
  rebuildPaths();
}

void DdpPlanner::setGoalRepeats(int repeats) {
  requireInt("goal_repeats", repeats, 1, 4095);
  options_.goal_repeats = repeats;
  rebuildPaths();
}

void DdpPlanner::setCostWeightEndEffector(double w) {
  requireReal("cost_weight_ee", w, 0.0, 1e6);
  options_.cost_weight_ee = w;
  rebuildPaths();
}

void DdpPlanner::setCostWeightCollision(double w) {
  requireReal("cost_weight_collision", w, 0.0, 1e6);
  options_.cost_weight_collision = w;
  rebuildPaths();
}

void DdpPlanner::setCollisionMargin(double metres) {
  requireReal("collision_margin", metres, 0.0, 1.0);
  options_.collision_margin = metres;
  rebuildPaths();
}

void DdpPlanner::setRetime(bool retime) {
  options_.retime = retime;
  rebuildPaths();
}

void DdpPlanner::setSeed(std::uint64_t seed) {
  options_.seed = seed;
  rebuildPaths();
  if (paths_) paths_->setSeed(seed);
}

void DdpPlanner::setMaxBatches(unsigned int batches) { max_batches_ = batches; }

void DdpPlanner::setSamplerOptions(const sampling::SamplerOptions& options) {
  sampling::validate(options);
  options_ = options;
  rebuildPaths();
}

void DdpPlanner::setModelDirectory(const std::string& dir) {
  model_dir_ = dir;
  if (dir.empty()) return;
  if (!scene_ && sampler_) scene_ = sampler_->world().scene();
  if (scene_) loadModels();  // else when scene_file is set
}

void DdpPlanner::setSceneFile(const std::string& path) {
  scene::Scene scene;
  try {
    scene = scene::loadScene(path);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("DdpPlanner: parameter 'scene_file': ") + e.what());
  }
  scene_file_ = path;
  scene_ = scene;
  if (!model_dir_.empty()) {
    loadModels();
  } else if (sampler_) {
    // Same models, new world: they must have been trained for this geometry.
    const sampling::ModelSet& models = sampler_->models();
    try {
      if (models.dense) models.dense->checkScene(*scene_);
      if (models.sparse) models.sparse->checkScene(*scene_);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("DdpPlanner: parameter 'scene_file': ") + e.what());
    }
    setSampler(std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(*scene_), models));
  }
}

void DdpPlanner::loadModels() {
  sampling::ModelSet models;
  try {
    models = sampling::ModelSet::loadDirectory(model_dir_, *scene_);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("DdpPlanner: parameter 'model_dir': ") + e.what());
  }
  setSampler(std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(*scene_),
                                                               std::move(models)));
}

void DdpPlanner::setSampler(std::shared_ptr<const sampling::DiffusionSampler> sampler) {
  sampler_ = std::move(sampler);
  paths_.reset();
  rebuildPaths();
}

void DdpPlanner::rebuildPaths() {
  if (!sampler_) return;
  // The options may be inconsistent between two setParams() entries; they are checked when
  // solving. Until then the DiffusionPaths keeps the last consistent ones.
  try {
    sampling::validate(options_);
  } catch (const std::invalid_argument&) {
    return;
  }
  if (!paths_) {
    paths_ = std::make_shared<DiffusionPaths>(si_, sampler_, options_);
    if (pdef_) paths_->setProblemDefinition(pdef_);
  } else {
    paths_->setOptions(options_);
  }
}

// ---------------------------------------------------------------- life cycle

void DdpPlanner::setup() {
  Planner::setup();
  requireSupportedSpace(*si_->getStateSpace(), getName());
  if (!sampler_) {
    OMPL_WARN("%s: no diffusion model yet: set the parameters model_dir and scene_file before solving", getName().c_str());
  }
}

void DdpPlanner::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  Planner::setProblemDefinition(pdef);
  if (paths_) paths_->setProblemDefinition(pdef);
  resetSearch();
}

void DdpPlanner::clearQuery() {
  Planner::clearQuery();
  resetSearch();
}

void DdpPlanner::clear() {
  Planner::clear();
  resetSearch();
}

void DdpPlanner::resetSearch() {
  explored_.clear();
  explored_solves_.clear();
  best_solution_.reset();
  best_approximate_.reset();
  best_approximate_distance_ = kInf;
  best_cost_ = kInf;
  batches_ = 0;
  samples_ = 0;
  valid_samples_ = 0;
  steps_ = 0;
  denoise_seconds_ = 0.0;
  if (paths_) paths_->reset();
}

ob::PlannerStatus DdpPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (!sampler_) {
    OMPL_ERROR("%s: no diffusion model: set the parameters model_dir and scene_file, or construct it with a sampler",
               getName().c_str());
    return ob::PlannerStatus::ABORT;
  }
  try {
    sampling::validate(options_);
    sampler_->models().forStrategy(options_.strategy);
  } catch (const std::exception& e) {
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    return ob::PlannerStatus::ABORT;
  }
  rebuildPaths();
  if (paths_->getProblemDefinition() != pdef_) paths_->setProblemDefinition(pdef_);

  const ob::OptimizationObjectivePtr opt = detail::objectiveOf(si_, *pdef_);
  const ob::ReportIntermediateSolutionFn& report = pdef_->getIntermediateSolutionCallback();
  const std::function<bool()> stop = [&ptc] { return ptc.eval(); };
  unsigned int drawn = 0;
  while (!ptc && (max_batches_ == 0 || drawn < max_batches_)) {
    const BatchStatus status = paths_->sampleNew(stop);
    steps_ = steps_ + static_cast<unsigned int>(paths_->lastSteps());
    denoise_seconds_ = denoise_seconds_ + paths_->lastDenoiseSeconds();
    if (status == BatchStatus::Stopped) break;
    if (status != BatchStatus::Ready) {
      OMPL_ERROR("%s: %s", getName().c_str(), toString(status));
      switch (status) {
        case BatchStatus::InvalidGoal: return ob::PlannerStatus::INVALID_GOAL;
        case BatchStatus::UnrecognizedGoal: return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        default: return ob::PlannerStatus::INVALID_START;
      }
    }
    ++drawn;
    const std::shared_ptr<const DiffusionBatch> batch = paths_->batch();
    batches_ = batches_ + 1;
    samples_ = samples_ + static_cast<unsigned int>(batch->paths.size());
    valid_samples_ = valid_samples_ + static_cast<unsigned int>(batch->solving());
    for (std::size_t i = 0; i < batch->paths.size(); ++i) {
      if (batch->valid_prefix[i] < 2) continue;
      explored_.push_back(std::make_shared<og::PathGeometric>(prefixOf(si_, *batch->paths[i], batch->valid_prefix[i])));
      explored_solves_.push_back(batch->solves[i]);
    }
    if (batch->best_solution >= 0) {
      const auto b = static_cast<std::size_t>(batch->best_solution);
      const ob::Cost cost(batch->cost[b]);
      if (!best_solution_ || opt->isCostBetterThan(cost, ob::Cost(best_cost_))) {
        best_solution_ = std::make_shared<og::PathGeometric>(*batch->paths[b]);
        best_cost_ = cost.value();
        if (report) {
          std::vector<const ob::State*> states;
          for (std::size_t k = 1; k + 1 < best_solution_->getStateCount(); ++k) states.push_back(best_solution_->getState(k));
          report(this, states, cost);
        }
      }
      break;  // this call found an exact solution
    }
    if (batch->best_prefix >= 0) {
      const auto b = static_cast<std::size_t>(batch->best_prefix);
      if (batch->valid_prefix[b] >= 2 && batch->goal_distance[b] < best_approximate_distance_) {
        best_approximate_ = std::make_shared<og::PathGeometric>(prefixOf(si_, *batch->paths[b], batch->valid_prefix[b]));
        best_approximate_distance_ = batch->goal_distance[b];
      }
    }
  }
  OMPL_INFORM("%s: %u batches, %u of %u sampled paths valid, %.3f s denoising", getName().c_str(), getBatchCount(),
              getValidSampleCount(), getSampleCount(), getDenoiseSeconds());

  if (best_solution_) {
    ob::PlannerSolution psol(std::make_shared<og::PathGeometric>(*best_solution_));
    psol.setPlannerName(getName());
    psol.setOptimized(opt, ob::Cost(best_cost_), opt->isSatisfied(ob::Cost(best_cost_)));
    pdef_->addSolutionPath(psol);
    return {true, false};
  }
  if (best_approximate_) {
    pdef_->addSolutionPath(std::make_shared<og::PathGeometric>(*best_approximate_), true, best_approximate_distance_, getName());
    return {true, true};
  }
  return ob::PlannerStatus::TIMEOUT;
}

void DdpPlanner::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  for (std::size_t p = 0; p < explored_.size(); ++p) {
    const og::PathGeometric& path = *explored_[p];
    // Each path owns its copy of the start state; OMPL tells vertices apart by state pointer,
    // so the chains share the first path's start vertex.
    const ob::State* start = explored_.front()->getState(0);
    data.addStartVertex(ob::PlannerDataVertex(start));
    for (std::size_t i = 1; i < path.getStateCount(); ++i) {
      const ob::State* from = i == 1 ? start : path.getState(i - 1);
      data.addEdge(ob::PlannerDataVertex(from), ob::PlannerDataVertex(path.getState(i)));
    }
    if (explored_solves_[p]) data.markGoalState(path.getState(path.getStateCount() - 1));
  }
  data.properties["batches INTEGER"] = std::to_string(getBatchCount());
  data.properties["samples INTEGER"] = std::to_string(getSampleCount());
  data.properties["valid samples INTEGER"] = std::to_string(getValidSampleCount());
  data.properties["denoising steps INTEGER"] = std::to_string(getDenoisingStepCount());
  data.properties["denoise time REAL"] = ompl::toString(getDenoiseSeconds());
}

}  // namespace ompl_ddp::planner
