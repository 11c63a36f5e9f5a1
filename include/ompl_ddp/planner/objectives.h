// The planners' optimisation objectives: path length (OMPL's), or path length traded against
// clearance, for a hand that should keep off the obstacles by more than the bare margin.
#pragma once

#include <string>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

namespace ompl_ddp::planner {

enum class Objective { Length, Clearance };

const char* toString(Objective objective);
/// "length" or "clearance"; std::invalid_argument naming the known ones otherwise.
Objective objectiveFromString(const std::string& name);

/// The clearance term's settings: J = ∫ (1 + weight · max(0, 1 − c(s) / reference)²) ds.
struct ClearanceTerm {
  double weight{1.0};       ///< in [0, 100]; 0 is path length
  double reference{0.1};    ///< metres, in (0, 1]: clearance beyond it costs nothing extra
  /// std::invalid_argument naming the field and the value when out of range.
  void validate() const;
};

/**
   OMPL's path length whose informed sampler gives up after kMaxSampleAttempts attempts a
   sample, whatever the planner asks for. OMPL 1.5's BIT* asks PathLengthDirectInfSampler for
   UINT_MAX attempts; in SE(3), where that sampler draws the rotations uniformly, one call can
   spend them all once the informed set is small (BIT* did not return here from a benchmark's
   second query). RRT* asks for 100. Outside a space of positions its sampling between two
   costs, which BIT* alone calls, keeps a sample whose whole-state heuristic (start → state →
   goal, rotations included) is at least the lower cost: BIT* 1.5 sets that cost to the start's
   whole-state cost-to-go, and OMPL's sampler compares it with the positions' heuristic alone,
   so that BIT* drew no sample for a goal whose rotation differs by 1 rad or more.
*/
class PathLengthObjective : public ompl::base::PathLengthOptimizationObjective {
public:
  static constexpr unsigned int kMaxSampleAttempts = 100;
  explicit PathLengthObjective(const ompl::base::SpaceInformationPtr& si);
  ompl::base::InformedSamplerPtr allocInformedStateSampler(const ompl::base::ProblemDefinitionPtr& pdef,
                                                           unsigned int max_calls) const override;
};

/**
   Path length with a clearance term: a motion of length d between states a and b costs
   d · (1 + weight · (p(a) + p(b)) / 2) with p(s) = max(0, 1 − c(s) / reference)², c the
   SpaceInformation's clearance() (the trapezoid rule over the motion's ends). A path that runs
   along the obstacles at the margin pays up to (1 + weight) per metre, one with `reference` of
   clearance pays its length. Every cost is at least the path's length, so path length's
   heuristics and its informed sampler (Informed RRT*, BIT*) are admissible here: the sampler is
   inherited, with PathLengthObjective's bound on its attempts, and motionCostHeuristic is the
   motion's length (OMPL's path length returns motionCost there, which for this objective is
   neither a lower bound, a detour away from an obstacle can cost less than the straight motion
   past it, nor cheap: two clearance queries for every edge BIT* orders).
*/
class ClearanceLengthObjective : public PathLengthObjective {
public:
  ClearanceLengthObjective(const ompl::base::SpaceInformationPtr& si, const ClearanceTerm& term);
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// The motion's length: admissible, and no clearance query.
  ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// p(s) of the formula above.
  double penalty(const ompl::base::State* s) const;
  const ClearanceTerm& term() const { return term_; }

private:
  ClearanceTerm term_;
};

/// The objective by kind (PathLengthObjective or ClearanceLengthObjective, the term used by
/// Clearance only), with an infinite cost threshold.
ompl::base::OptimizationObjectivePtr makeObjective(const ompl::base::SpaceInformationPtr& si, Objective objective,
                                                   const ClearanceTerm& term = {});

}  // namespace ompl_ddp::planner
