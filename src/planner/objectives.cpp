#include "ompl_ddp/planner/objectives.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

PathLengthObjective::PathLengthObjective(const ob::SpaceInformationPtr& si) : ob::PathLengthOptimizationObjective(si) {}

ob::InformedSamplerPtr PathLengthObjective::allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls) const {
  return ob::PathLengthOptimizationObjective::allocInformedStateSampler(pdef, std::min(max_calls, kMaxSampleAttempts));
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
