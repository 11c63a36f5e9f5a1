#include "ompl_ddp/planner/seeded_rrtstar.h"

#include <cmath>
#include <limits>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/PlannerData.h>
#include <ompl/util/Exception.h>

#include "ompl_ddp/planner/state_space.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

SeededRRTstar::SeededRRTstar(const ob::SpaceInformationPtr& si, std::shared_ptr<DiffusionBatchCache> cache,
                             const DiffusionSamplingMix& mix)
    : og::RRTstar(si),
      seed_(si, std::move(cache), mix, "SeededRRTstar", params_,
            [this] {
              sampler_.reset();
              infSampler_.reset();
            }),
      seed_cost_(std::numeric_limits<double>::quiet_NaN()) {
  setName("SeededRRTstar");
}

SeededRRTstar::~SeededRRTstar() = default;

void SeededRRTstar::clear() {
  RRTstar::clear();
  seed_cost_ = std::numeric_limits<double>::quiet_NaN();
  seed_states_ = 0;
  seed_.reset();
}

void SeededRRTstar::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  RRTstar::setProblemDefinition(pdef);
  seed_.setProblemDefinition(pdef);
}

ob::PlannerStatus SeededRRTstar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  if (startMotions_.empty() && pis_.haveMoreStartStates()) {
    // The first solve() for this problem: add the start states as RRTstar::solve() would
    // (it then skips them), and hang the seed path from the first one.
    while (const ob::State* st = pis_.nextStart()) {
      auto* motion = new Motion(si_);
      si_->copyState(motion->state, st);
      motion->cost = opt_->identityCost();
      nn_->add(motion);
      startMotions_.push_back(motion);
    }
    const std::shared_ptr<og::PathGeometric> seed = seed_.seedPath(pdef_, ptc, getName());
    if (seed && seed->getStateCount() > 0 && !startMotions_.empty()) insertSeed(*seed, validPrefixLength(*si_, *seed));
  }
  if (!sampler_ && seed_.paths() && !getInformedSampling() && !getSampleRejection()) {
    sampler_ = std::make_shared<DiffusionStateSampler>(si_->getStateSpace().get(), seed_.paths(), seed_.mix());
  }
  if (!infSampler_ && seed_.paths() && getInformedSampling()) {
    // Informed RRT*: diffusion states inside the informed set mixed with the objective's own
    // informed samples (RRTstar::solve() allocates a sampler only when it has none).
    infSampler_ = std::make_shared<DiffusionInformedSampler>(pdef_, numSampleAttempts_,
                                                             opt_->allocInformedStateSampler(pdef_, numSampleAttempts_), seed_.paths(),
                                                             seed_.mix());
  }
  return RRTstar::solve(ptc);
}

void SeededRRTstar::insertSeed(const og::PathGeometric& path, std::size_t valid_states) {
  Motion* parent = startMotions_.front();
  std::size_t first = 0;
  if (si_->distance(parent->state, path.getState(0)) <= 1e-9) {
    first = 1;  // the path starts at the tree's start state
  } else if (!si_->checkMotion(parent->state, path.getState(0))) {
    OMPL_WARN("%s: the seed path does not start at the start state and cannot be joined to it; not used", getName().c_str());
    return;
  }
  for (std::size_t i = first; i < valid_states; ++i) {
    auto* motion = new Motion(si_);
    si_->copyState(motion->state, path.getState(i));
    motion->parent = parent;
    motion->incCost = opt_->motionCost(parent->state, motion->state);
    motion->cost = opt_->combineCosts(parent->cost, motion->incCost);
    parent->children.push_back(motion);
    nn_->add(motion);
    parent = motion;
    ++seed_states_;
  }
  const ob::Goal& goal = *pdef_->getGoal();
  if (valid_states != path.getStateCount() || !goal.isSatisfied(parent->state) || parent == startMotions_.front()) {
    OMPL_INFORM("%s: seeded the tree with %u states of a diffusion path that does not reach the goal", getName().c_str(),
                seed_states_);
    return;
  }
  parent->inGoal = true;
  goalMotions_.push_back(parent);
  bestGoalMotion_ = parent;
  bestCost_ = parent->cost;
  seed_cost_ = bestCost_.value();
  OMPL_INFORM("%s: seeded the tree with a diffusion path of %u states and cost %.4f", getName().c_str(), seed_states_, seed_cost_);
  if (const ob::ReportIntermediateSolutionFn& report = pdef_->getIntermediateSolutionCallback()) {
    // The same order RRTstar reports its own solutions in: from the goal's parent back to the
    // state after the start.
    std::vector<const ob::State*> states;
    for (const Motion* m = parent->parent; m != nullptr && m->parent != nullptr; m = m->parent) states.push_back(m->state);
    report(this, states, bestCost_);
  }
}

void SeededRRTstar::getPlannerData(ob::PlannerData& data) const {
  RRTstar::getPlannerData(data);
  unsigned long drawn = 0;
  if (const auto* diffusion = dynamic_cast<const DiffusionStateSampler*>(sampler_.get())) drawn = diffusion->diffusionSamples();
  if (const auto* informed = dynamic_cast<const DiffusionInformedSampler*>(infSampler_.get())) drawn = informed->diffusionSamples();
  seed_.addProperties(data, seed_states_, drawn);
}

}  // namespace ompl_ddp::planner
