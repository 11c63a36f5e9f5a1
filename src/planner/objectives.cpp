#include "ompl_ddp/planner/objectives.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ompl/base/samplers/informed/PathLengthDirectInfSampler.h>

#include "ompl_ddp/util/format.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;

const char* toString(Objective objective) {
  switch (objective) {
    case Objective::Length: return "length";
    case Objective::Clearance: return "clearance";
  }
  return "?";
}

Objective objectiveFromString(const std::string& name) {
  for (Objective o : {Objective::Length, Objective::Clearance}) {
    if (name == toString(o)) return o;
  }
  throw std::invalid_argument("unknown objective \"" + name + "\" (known: length, clearance)");
}

void ClearanceTerm::validate() const {
  if (!(weight >= 0 && weight <= 100)) throw std::invalid_argument(util::format("clearance weight must be in [0, 100], got %g", weight));
  if (!(reference > 0 && reference <= 1)) {
    throw std::invalid_argument(util::format("clearance reference must be in (0, 1] m, got %g", reference));
  }
}

namespace {

// OMPL's direct informed sampler, whose sampling between two costs (BIT*'s only) keeps a state
// whose whole-state heuristic (start → state → goal, rotations included) lies between them.
// OMPL's measures the state by its positions alone, but BIT* 1.5 sets the lower cost to its
// start's cost-to-go in the whole space: where the goal's rotation differs, no position reaches
// it, and BIT* drew no sample at all.
class WholeStateInfSampler : public ob::PathLengthDirectInfSampler {
public:
  static constexpr int kDraws = 10;
  using ob::PathLengthDirectInfSampler::PathLengthDirectInfSampler;

  // OMPL's own, unchanged: declared again because the override below hides it (the using
  // declaration cannot name it, a private overload shares its name).
  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    return ob::PathLengthDirectInfSampler::sampleUniform(state, max_cost);
  }

  bool sampleUniform(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (int draw = 0; draw < kDraws; ++draw) {
      if (!sampleUniform(state, max_cost)) continue;
      const ob::Cost h = ob::InformedSampler::heuristicSolnCost(state);
      if (!opt_->isCostBetterThan(h, min_cost) && opt_->isCostBetterThan(h, max_cost)) return true;
    }
    return false;
  }
};

}  // namespace

PathLengthObjective::PathLengthObjective(const ob::SpaceInformationPtr& si) : ob::PathLengthOptimizationObjective(si) {}

ob::InformedSamplerPtr PathLengthObjective::allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls) const {
  const unsigned int attempts = std::min(max_calls, kMaxSampleAttempts);
  if (si_->getStateSpace()->getType() == ob::STATE_SPACE_REAL_VECTOR) {
    return ob::PathLengthOptimizationObjective::allocInformedStateSampler(pdef, attempts);
  }
  return std::make_shared<WholeStateInfSampler>(pdef, attempts);
}

ClearanceLengthObjective::ClearanceLengthObjective(const ob::SpaceInformationPtr& si, const ClearanceTerm& term)
    : PathLengthObjective(si), term_(term) {
  term_.validate();
  description_ = "Path length with clearance (weight " + util::format("%g", term_.weight) + ", reference " +
                 util::format("%g", term_.reference) + " m)";
}

double ClearanceLengthObjective::penalty(const ob::State* s) const {
  const double shortfall = std::max(0.0, 1.0 - si_->getStateValidityChecker()->clearance(s) / term_.reference);
  return shortfall * shortfall;
}

ob::Cost ClearanceLengthObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const double d = si_->distance(s1, s2);
  if (term_.weight == 0) return ob::Cost(d);
  return ob::Cost(d * (1.0 + term_.weight * 0.5 * (penalty(s1) + penalty(s2))));
}

ob::Cost ClearanceLengthObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(si_->distance(s1, s2));
}

ob::OptimizationObjectivePtr makeObjective(const ob::SpaceInformationPtr& si, Objective objective, const ClearanceTerm& term) {
  ob::OptimizationObjectivePtr o;
  if (objective == Objective::Clearance) {
    o = std::make_shared<ClearanceLengthObjective>(si, term);
  } else {
    o = std::make_shared<PathLengthObjective>(si);
  }
  o->setCostThreshold(o->infiniteCost());
  return o;
}

}  // namespace ompl_ddp::planner
