// Planner parameters from a file in the layout of MoveIt's ompl_planning.yaml
// (config/ompl_planning.yaml is the example): one entry of planner_configs, as the string map
// that planner->params().setParams() takes.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <ompl/base/OptimizationObjective.h>

#include "ompl_ddp/planner/objectives.h"

namespace ompl_ddp::planner {

struct PlannerConfig {
  std::string type;                               ///< e.g. "ompl_ddp::planner::DdpPlanner"
  std::map<std::string, std::string> parameters;  ///< every other key, as text
  /// The problem's objective, when the entry names one (MoveIt's key optimization_objective:
  /// PathLengthOptimizationObjective or ClearanceLengthObjective, with clearance_weight and
  /// clearance_reference for the latter). Not a planner parameter: give it to the problem
  /// (makeObjective(si, config), SimpleSetup::setOptimizationObjective).
  std::optional<Objective> objective;
  ClearanceTerm clearance;
};

/// Reads planner_configs/<name> of a YAML file. Throws std::runtime_error naming the file and
/// the entry when the file cannot be read, the entry is missing (listing the known ones), or
/// a value is not a scalar, and naming the key and value of an unknown objective or a clearance
/// term out of range.
PlannerConfig readPlannerConfig(const std::string& file, const std::string& name);

/// The entry's objective for the problem of `si`; null when the entry names none.
ompl::base::OptimizationObjectivePtr makeObjective(const ompl::base::SpaceInformationPtr& si, const PlannerConfig& config);

}  // namespace ompl_ddp::planner
