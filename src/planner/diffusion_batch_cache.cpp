#include "ompl_ddp/planner/diffusion_batch_cache.h"

#include <chrono>
#include <limits>

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "ompl_ddp/planner/state_space.h"
#include "problem.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace detail {

BatchStatus problemEnds(const ob::SpaceInformation& si, const ob::ProblemDefinition& pdef, ob::State* start, ob::State* goal) {
  if (pdef.getStartStateCount() == 0 || !pdef.getGoal()) return BatchStatus::NoProblem;
  bool have_start = false;
  for (unsigned i = 0; i < pdef.getStartStateCount() && !have_start; ++i) {
    const ob::State* s = pdef.getStartState(i);
    if (si.satisfiesBounds(s) && si.isValid(s)) {
      si.copyState(start, s);
      have_start = true;
    }
  }
  if (!have_start) return BatchStatus::InvalidStart;
  const ob::Goal* g = pdef.getGoal().get();
  if (const auto* gs = dynamic_cast<const ob::GoalState*>(g)) {
    const ob::State* s = gs->getState();
    if (s == nullptr || !si.satisfiesBounds(s) || !si.isValid(s)) return BatchStatus::InvalidGoal;
    si.copyState(goal, s);
    return BatchStatus::Ready;
  }
  if (const auto* region = dynamic_cast<const ob::GoalSampleableRegion*>(g)) {
    if (!region->couldSample()) return BatchStatus::InvalidGoal;
    for (int attempt = 0; attempt < 100; ++attempt) {
      region->sampleGoal(goal);
      if (si.satisfiesBounds(goal) && si.isValid(goal)) return BatchStatus::Ready;
    }
    return BatchStatus::InvalidGoal;
  }
  return BatchStatus::UnrecognizedGoal;
}

ob::OptimizationObjectivePtr objectiveOf(const ob::SpaceInformationPtr& si, const ob::ProblemDefinition& pdef) {
  if (pdef.hasOptimizationObjective()) return pdef.getOptimizationObjective();
  return std::make_shared<ob::PathLengthOptimizationObjective>(si);
}

std::shared_ptr<og::PathGeometric> seedPathOf(const ob::SpaceInformationPtr& si, const DiffusionBatch& batch) {
  if (batch.best_solution >= 0) return std::make_shared<og::PathGeometric>(*batch.paths[static_cast<std::size_t>(batch.best_solution)]);
  if (batch.best_prefix < 0) return nullptr;
  const auto b = static_cast<std::size_t>(batch.best_prefix);
  if (batch.valid_prefix[b] < 2) return nullptr;
  auto prefix = std::make_shared<og::PathGeometric>(si);
  for (std::size_t i = 0; i < batch.valid_prefix[b]; ++i) prefix->append(batch.paths[b]->getState(i));
  return prefix;
}

}  // namespace detail

const char* toString(BatchStatus status) {
  switch (status) {
    case BatchStatus::Ready: return "ready";
    case BatchStatus::Stopped: return "stopped";
    case BatchStatus::NoProblem: return "no start or goal";
    case BatchStatus::InvalidStart: return "invalid start";
    case BatchStatus::InvalidGoal: return "invalid goal";
    case BatchStatus::UnrecognizedGoal: return "unrecognized goal type";
  }
  return "?";
}

int DiffusionBatch::solving() const {
  int n = 0;
  for (bool s : solves) n += s ? 1 : 0;
  return n;
}

DiffusionBatchCache::DiffusionBatchCache(ob::SpaceInformationPtr si, std::shared_ptr<const sampling::DiffusionSampler> sampler,
                               const sampling::SamplerOptions& options)
    : si_(std::move(si)), sampler_(std::move(sampler)) {
  if (!si_) throw std::invalid_argument("DiffusionBatchCache: no SpaceInformation");
  if (!sampler_) throw std::invalid_argument("DiffusionBatchCache: no diffusion sampler");
  requireSupportedSpace(*si_->getStateSpace(), "DiffusionBatchCache");
  sampling::validate(options);
  options_ = options;
}

void DiffusionBatchCache::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  std::lock_guard<std::mutex> lock(mutex_);
  pdef_ = pdef;
  batch_.reset();
  failed_ = false;
}

ob::ProblemDefinitionPtr DiffusionBatchCache::getProblemDefinition() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pdef_;
}

void DiffusionBatchCache::setOptions(const sampling::SamplerOptions& options) {
  sampling::validate(options);
  std::lock_guard<std::mutex> lock(mutex_);
  if (options.seed != options_.seed) seed_offset_ = 0;
  options_ = options;
  failed_ = false;
}

void DiffusionBatchCache::setSeed(std::uint64_t seed) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.seed = seed;
  seed_offset_ = 0;
}

sampling::SamplerOptions DiffusionBatchCache::getOptions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return options_;
}

void DiffusionBatchCache::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  batch_.reset();
  failed_ = false;
}

std::shared_ptr<const DiffusionBatch> DiffusionBatchCache::batch() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return batch_;
}

std::uint64_t DiffusionBatchCache::batchesSampled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return batches_;
}

BatchStatus DiffusionBatchCache::lastStatus() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_status_;
}

int DiffusionBatchCache::lastSteps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_steps_;
}

double DiffusionBatchCache::lastDenoiseSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_denoise_seconds_;
}

BatchStatus DiffusionBatchCache::prepare(const std::function<bool()>& stop) {
  std::lock_guard<std::mutex> sampling(sampling_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (batch_) return BatchStatus::Ready;
  }
  return sampleLocked(stop);
}

BatchStatus DiffusionBatchCache::sampleNew(const std::function<bool()>& stop) {
  std::lock_guard<std::mutex> sampling(sampling_mutex_);
  return sampleLocked(stop);
}

namespace {

// Each sampled path as an OMPL path joining the problem's start and goal, checked against the
// problem: its valid prefix, whether it solves, its goal distance, its cost, its free states.
void addPaths(const ob::SpaceInformationPtr& si, const std::vector<geometry::Path>& paths, const ob::State* start,
              const ob::State* goal, const ob::OptimizationObjectivePtr& opt, const ob::Goal& g, DiffusionBatch& batch) {
  for (const geometry::Path& path : paths) {
    auto p = std::make_shared<og::PathGeometric>(toOmplPath(si, path, start, goal));
    const std::size_t prefix = validPrefixLength(*si, *p);
    double distance = std::numeric_limits<double>::infinity();
    const bool at_goal = prefix > 0 && g.isSatisfied(p->getState(prefix - 1), &distance);
    batch.valid_prefix.push_back(prefix);
    batch.solves.push_back(prefix == p->getStateCount() && at_goal);
    batch.goal_distance.push_back(distance);
    batch.cost.push_back(p->cost(opt).value());
    for (std::size_t i = 0; i < p->getStateCount(); ++i) {
      const ob::State* s = p->getState(i);
      if (i < prefix || (si->satisfiesBounds(s) && si->isValid(s))) batch.free_states.push_back(s);
    }
    batch.paths.push_back(std::move(p));
  }
}

// The cheapest solving path, and the valid prefix that ends nearest the goal (ties: the longer).
void pickBest(const ob::OptimizationObjective& opt, DiffusionBatch& batch) {
  for (std::size_t i = 0; i < batch.paths.size(); ++i) {
    const int b = static_cast<int>(i);
    if (batch.solves[i] &&
        (batch.best_solution < 0 ||
         opt.isCostBetterThan(ob::Cost(batch.cost[i]), ob::Cost(batch.cost[static_cast<std::size_t>(batch.best_solution)])))) {
      batch.best_solution = b;
    }
    if (batch.valid_prefix[i] == 0) continue;
    if (batch.best_prefix < 0) {
      batch.best_prefix = b;
      continue;
    }
    const auto bp = static_cast<std::size_t>(batch.best_prefix);
    if (batch.goal_distance[i] < batch.goal_distance[bp] ||
        (batch.goal_distance[i] == batch.goal_distance[bp] && batch.valid_prefix[i] > batch.valid_prefix[bp])) {
      batch.best_prefix = b;
    }
  }
}

}  // namespace

BatchStatus DiffusionBatchCache::sampleLocked(const std::function<bool()>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  ob::ProblemDefinitionPtr pdef;
  sampling::SamplerOptions options;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pdef = pdef_;
    options = options_;
    options.seed = options_.seed + seed_offset_;
  }
  const auto fail = [&](BatchStatus status) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_status_ = status;
    failed_ = status != BatchStatus::Stopped;
    return status;
  };
  if (!pdef) return fail(BatchStatus::NoProblem);

  const ob::StateSpace& space = *si_->getStateSpace();
  ob::ScopedState<> start(si_), goal(si_);
  const BatchStatus ends = detail::problemEnds(*si_, *pdef, start.get(), goal.get());
  if (ends != BatchStatus::Ready) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_steps_ = 0;
      last_denoise_seconds_ = 0;
    }
    return fail(ends);
  }
  const Eigen::Quaterniond orientation = sampler_->world().scene().default_orientation;
  auto batch = std::make_shared<DiffusionBatch>();
  batch->start = statePose(space, start.get(), orientation);
  batch->goal = statePose(space, goal.get(), orientation);
  batch->seed = options.seed;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++batches_;
    ++seed_offset_;
  }
  const sampling::SampleResult r = sampler_->sample(batch->start, batch->goal, options, stop);
  batch->steps = r.steps_done;
  batch->denoise_seconds = r.denoise_ms / 1000.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_steps_ = r.steps_done;
    last_denoise_seconds_ = batch->denoise_seconds;
  }
  if (r.stopped) return fail(BatchStatus::Stopped);

  const ob::OptimizationObjectivePtr opt = detail::objectiveOf(si_, *pdef);
  addPaths(si_, r.paths, start.get(), goal.get(), opt, *pdef->getGoal(), *batch);
  pickBest(*opt, *batch);
  batch->total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::lock_guard<std::mutex> lock(mutex_);
  batch_ = std::move(batch);
  last_status_ = BatchStatus::Ready;
  failed_ = false;
  return BatchStatus::Ready;
}

bool DiffusionBatchCache::drawState(ob::State* state, ompl::RNG& rng, double spread) {
  std::shared_ptr<const DiffusionBatch> b;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    b = batch_;
    if (!b && failed_) return false;
  }
  if (!b) {
    prepare();
    b = batch();
  }
  if (!b || b->free_states.empty()) return false;
  const auto i = static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(b->free_states.size()) - 1));
  si_->copyState(state, b->free_states[i]);
  if (spread > 0) {
    const ob::StateSpace& space = *si_->getStateSpace();
    geometry::Pose pose = statePose(space, state);
    for (int k = 0; k < 3; ++k) pose.position[k] += rng.gaussian(0.0, spread);
    setStatePose(space, pose, state);
    si_->enforceBounds(state);
  }
  return true;
}

}  // namespace ompl_ddp::planner
