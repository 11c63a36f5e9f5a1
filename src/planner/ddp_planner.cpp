#include "ompl_ddp/planner/ddp_planner.h"

#include <cmath>
#include <limits>
#include <variant>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/String.h>

#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/planner/state_space.h"
#include "ompl_ddp/planner/validity_scene.h"
#include "ompl_ddp/util/format.h"
#include "parameters.h"
#include "problem.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* kWho = "DdpPlanner";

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

DdpPlanner::DdpPlanner(const ob::SpaceInformationPtr& si, const std::string& model_dir) : DdpPlanner(si) {
  setModelDirectory(model_dir);
  if (!any_scene_models_) {
    throw std::invalid_argument("DdpPlanner: " + model_dir + ": its models plan only in the scene they were trained for; "
                                "give that scene (the constructor with a scene, or the parameter scene_file)");
  }
}

DdpPlanner::~DdpPlanner() = default;

void DdpPlanner::declareParameters() {
  // Every parameter reads its own text (planner/parameters.h), so that setParams() refuses any
  // bad value with a message instead of throwing. The sampler's options come from their table.
  for (const SamplerParameter& p : samplerParameters()) {
    detail::declareTextParam(params_, p.name, [this, &p](const std::string& v) { setOptionText(p, v); },
                             [this, &p] { return parameterText(options_, p); }, rangeSuggestion(p));
  }
  const PlannerParameter& batches = plannerParameter("max_batches");
  detail::declareTextParam(
      params_, batches.name,
      [this, &batches](const std::string& v) {
        setMaxBatches(static_cast<unsigned int>(detail::parseInteger(kWho, batches.name, v, static_cast<long long>(batches.low),
                                                                     static_cast<long long>(batches.high))));
      },
      [this] { return std::to_string(getMaxBatches()); },
      util::format("%g:1:%g", batches.low, batches.high));
  detail::declareTextParam(params_, "model_dir", [this](const std::string& v) { setModelDirectory(v); },
                           [this] { return getModelDirectory(); });
  detail::declareTextParam(params_, "scene_file", [this](const std::string& v) { setSceneFile(v); }, [this] { return getSceneFile(); });
}

// ---------------------------------------------------------------- parameters

void DdpPlanner::setOption(const char* name, double value) {
  setParameter(options_, samplerParameter(name), value, kWho);
  rebuildPaths();
}

void DdpPlanner::setOptionText(const SamplerParameter& parameter, const std::string& text) {
  setParameterText(options_, parameter, text, kWho);
  rebuildPaths();
  // A seed given by name restarts the seed sequence, even when it is the current one.
  if (std::holds_alternative<std::uint64_t sampling::SamplerOptions::*>(parameter.field) && paths_) paths_->setSeed(options_.seed);
}

void DdpPlanner::setStrategy(const std::string& name) { setOptionText(samplerParameter("strategy"), name); }
std::string DdpPlanner::getStrategy() const { return sampling::toString(options_.strategy); }
void DdpPlanner::setHorizon(int horizon) { setOption("horizon", horizon); }
void DdpPlanner::setSamples(int samples) { setOption("samples", samples); }
void DdpPlanner::setSteps(int steps) { setOption("steps", steps); }
void DdpPlanner::setEta(double eta) { setOption("eta", eta); }
void DdpPlanner::setGuidanceScale(double w) { setOption("guidance_scale", w); }
void DdpPlanner::setLateGuidanceScale(double w) { setOption("late_guidance_scale", w); }
void DdpPlanner::setGuidanceSwitch(double fraction) { setOption("guidance_switch", fraction); }
void DdpPlanner::setReturnCondition(double c) { setOption("return_condition", c); }
double DdpPlanner::getReturnCondition() const { return options_.return_condition.value_or(std::numeric_limits<double>::quiet_NaN()); }
void DdpPlanner::setReturnConditionText(const std::string& text) { setOptionText(samplerParameter("return_condition"), text); }
std::string DdpPlanner::getReturnConditionText() const { return parameterText(options_, samplerParameter("return_condition")); }
void DdpPlanner::setStartRepeats(int repeats) { setOption("start_repeats", repeats); }
void DdpPlanner::setGoalRepeats(int repeats) { setOption("goal_repeats", repeats); }
void DdpPlanner::setCostWeightEndEffector(double w) { setOption("cost_weight_ee", w); }
void DdpPlanner::setCostWeightCollision(double w) { setOption("cost_weight_collision", w); }
void DdpPlanner::setCollisionMargin(double metres) { setOption("collision_margin", metres); }
void DdpPlanner::setRetime(bool retime) { setOption("retime", retime ? 1 : 0); }
void DdpPlanner::setPreferShort(bool prefer_short) { setOption("prefer_short", prefer_short ? 1 : 0); }
void DdpPlanner::setStartNoise(double fraction) { setOption("start_noise", fraction); }
void DdpPlanner::setHarmonize(int passes) { setOption("harmonize", passes); }
void DdpPlanner::setSteer(double steer) { setOption("steer", steer); }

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
  any_scene_models_.reset();
  if (dir.empty()) return;
  if (!scene_ && sampler_ && !scene_checker_) scene_ = sampler_->world().scene();
  if (scene_) {
    loadModels();
    return;
  }
  sampling::ModelSet models;
  try {
    models = sampling::ModelSet::loadDirectory(dir);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("DdpPlanner: parameter 'model_dir': ") + e.what());
  }
  if (models.anyScene()) {  // the scene comes from the validity checker when solving
    any_scene_models_ = std::move(models);
    // Such a model plans with the preset general (its light collision cost and its start from
    // the scene's route) unless a collision cost was chosen.
    if (!options_.cost_weight_collision) {
      const sampling::SamplerOptions& general = sampling::samplerPreset("general").options;
      options_.cost_weight_collision = general.cost_weight_collision;
      options_.collision_margin = general.collision_margin;
      options_.start_noise = general.start_noise;
      options_.route_start = general.route_start;
    }
    sampler_.reset();
    paths_.reset();
    scene_checker_ = nullptr;
  }  // else the models are loaded again when scene_file is set
}

void DdpPlanner::readSceneFromValidityChecker() {
  const ob::StateValidityChecker* checker = si_->getStateValidityChecker().get();
  if (sampler_ && scene_checker_ == checker) return;
  const model::NetworkConfig& network = (any_scene_models_->dense ? any_scene_models_->dense : any_scene_models_->sparse)->info().network;
  const double resolution = network.scene_input == model::SceneInput::None ? 0.01 : network.scene_resolution;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  if (pdef_ && pdef_->getStartStateCount() > 0) {
    orientation = statePose(*si_->getStateSpace(), pdef_->getStartState(0)).orientation;
  }
  const scene::Scene scene = sceneFromValidityChecker(*si_, resolution, orientation);
  if (any_scene_models_->dense) any_scene_models_->dense->checkScene(scene);
  if (any_scene_models_->sparse) any_scene_models_->sparse->checkScene(scene);
  sampler_ = std::make_shared<const sampling::DiffusionSampler>(std::make_shared<const scene::CollisionWorld>(scene), *any_scene_models_);
  paths_.reset();
  rebuildPaths();
  scene_checker_ = checker;
  OMPL_INFORM("%s: read the scene from the validity checker: %zu boxes at %g m", getName().c_str(), scene.obstacles.size(), resolution);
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
  any_scene_models_.reset();
  scene_checker_ = nullptr;
  paths_.reset();
  rebuildPaths();
}

void DdpPlanner::rebuildPaths() {
  if (!sampler_) return;
  // The options may be inconsistent between two setParams() entries; they are checked when
  // solving. Until then the DiffusionBatchCache keeps the last consistent ones.
  try {
    sampling::validate(options_);
  } catch (const std::invalid_argument&) {
    return;
  }
  if (!paths_) {
    paths_ = std::make_shared<DiffusionBatchCache>(si_, sampler_, options_);
    if (pdef_) paths_->setProblemDefinition(pdef_);
  } else {
    paths_->setOptions(options_);
  }
}

// ---------------------------------------------------------------- life cycle

void DdpPlanner::setup() {
  Planner::setup();
  requireSupportedSpace(*si_->getStateSpace(), getName());
  if (!sampler_ && !any_scene_models_) {  // models of any scene read the scene when solving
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
  if (any_scene_models_) {  // the user's scene may have changed: read it again when solving
    sampler_.reset();
    paths_.reset();
    scene_checker_ = nullptr;
  }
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

bool DdpPlanner::readyToSolve() {
  if (any_scene_models_) {
    try {
      readSceneFromValidityChecker();
    } catch (const std::exception& e) {
      OMPL_ERROR("%s: %s", getName().c_str(), e.what());
      return false;
    }
  }
  if (!sampler_) {
    OMPL_ERROR("%s: no diffusion model: set the parameters model_dir and scene_file, or construct it with a sampler",
               getName().c_str());
    return false;
  }
  try {
    sampling::validate(options_);
    sampler_->models().forStrategy(options_.strategy, options_.distilled);
  } catch (const std::exception& e) {
    OMPL_ERROR("%s: %s", getName().c_str(), e.what());
    return false;
  }
  rebuildPaths();
  if (paths_->getProblemDefinition() != pdef_) paths_->setProblemDefinition(pdef_);
  return true;
}

bool DdpPlanner::takeBatch(const DiffusionBatch& batch, const ob::OptimizationObjective& opt) {
  batches_ = batches_ + 1;
  samples_ = samples_ + static_cast<unsigned int>(batch.paths.size());
  valid_samples_ = valid_samples_ + static_cast<unsigned int>(batch.solving());
  for (std::size_t i = 0; i < batch.paths.size(); ++i) {
    if (batch.valid_prefix[i] < 2) continue;
    explored_.push_back(std::make_shared<og::PathGeometric>(prefixOf(si_, *batch.paths[i], batch.valid_prefix[i])));
    explored_solves_.push_back(batch.solves[i]);
  }
  if (batch.best_solution >= 0) {
    const auto b = static_cast<std::size_t>(batch.best_solution);
    const ob::Cost cost(batch.cost[b]);
    if (!best_solution_ || opt.isCostBetterThan(cost, ob::Cost(best_cost_))) {
      best_solution_ = std::make_shared<og::PathGeometric>(*batch.paths[b]);
      best_cost_ = cost.value();
      if (const ob::ReportIntermediateSolutionFn& report = pdef_->getIntermediateSolutionCallback()) {
        std::vector<const ob::State*> states;
        for (std::size_t k = 1; k + 1 < best_solution_->getStateCount(); ++k) states.push_back(best_solution_->getState(k));
        report(this, states, cost);
      }
    }
    return true;
  }
  if (batch.best_prefix >= 0) {
    const auto b = static_cast<std::size_t>(batch.best_prefix);
    if (batch.valid_prefix[b] >= 2 && batch.goal_distance[b] < best_approximate_distance_) {
      best_approximate_ = std::make_shared<og::PathGeometric>(prefixOf(si_, *batch.paths[b], batch.valid_prefix[b]));
      best_approximate_distance_ = batch.goal_distance[b];
    }
  }
  return false;
}

ob::PlannerStatus DdpPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (!readyToSolve()) return ob::PlannerStatus::ABORT;
  const ob::OptimizationObjectivePtr opt = detail::objectiveOf(si_, *pdef_);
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
    if (takeBatch(*paths_->batch(), *opt)) break;  // this call found an exact solution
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
