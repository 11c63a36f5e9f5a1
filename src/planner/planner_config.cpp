#include "ompl_ddp/planner/planner_config.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace ompl_ddp::planner {

namespace {

// MoveIt's names of the objectives, and ours.
Objective objectiveFromConfig(const std::string& where, const std::string& value) {
  if (value == "PathLengthOptimizationObjective" || value == "length") return Objective::Length;
  if (value == "ClearanceLengthObjective" || value == "clearance") return Objective::Clearance;
  throw std::runtime_error(where + ": unknown objective \"" + value +
                           "\" (known: PathLengthOptimizationObjective, ClearanceLengthObjective; or length, clearance)");
}

double number(const std::string& where, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(where + ": expected a number, got \"" + value + "\"");
}

}  // namespace

PlannerConfig readPlannerConfig(const std::string& file, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  const YAML::Node configs = root["planner_configs"];
  if (!configs || !configs.IsMap()) throw std::runtime_error(file + ": no planner_configs map");
  const YAML::Node entry = configs[name];
  if (!entry) {
    std::string known;
    for (const auto& kv : configs) known += (known.empty() ? "" : ", ") + kv.first.as<std::string>();
    throw std::runtime_error(file + ": planner_configs has no entry '" + name + "' (known: " + known + ")");
  }
  if (!entry.IsMap()) throw std::runtime_error(file + ": planner_configs/" + name + " is not a map");
  PlannerConfig config;
  const std::string where = file + ": planner_configs/" + name + "/";
  for (const auto& kv : entry) {
    const std::string key = kv.first.as<std::string>();
    if (!kv.second.IsScalar()) throw std::runtime_error(where + key + " is not a scalar");
    const std::string value = kv.second.as<std::string>();
    if (key == "type") {
      config.type = value;
    } else if (key == "optimization_objective") {
      config.objective = objectiveFromConfig(where + key, value);
    } else if (key == "clearance_weight") {
      config.clearance.weight = number(where + key, value);
    } else if (key == "clearance_reference") {
      config.clearance.reference = number(where + key, value);
    } else {
      config.parameters[key] = value;
    }
  }
  try {
    config.clearance.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file + ": planner_configs/" + name + ": " + e.what());
  }
  return config;
}

ompl::base::OptimizationObjectivePtr makeObjective(const ompl::base::SpaceInformationPtr& si, const PlannerConfig& config) {
  if (!config.objective) return nullptr;
  return makeObjective(si, *config.objective, config.clearance);
}

}  // namespace ompl_ddp::planner
