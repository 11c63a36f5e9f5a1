#include "ompl_ddp/planner/planner_factory.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "ompl_ddp/planner/ddp_planner.h"
#include "ompl_ddp/planner/objectives.h"
#include "ompl_ddp/planner/seeded_prm.h"
#include "ompl_ddp/planner/seeded_rrtstar.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr const char* kDdpPrefix = "ddp-";

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// BIT* whose only progress property is its best cost. OMPL's Benchmark reads the progress
// properties from another thread while the planner runs; BIT*'s vertex and sample counts walk
// its nearest-neighbour structure, which the planner changes meanwhile (a crash in SE(3) here),
// whereas the best cost is one number. Outside a space of positions alone it needs an
// objective whose informed sampler gives up (PathLengthObjective): OMPL 1.5's BIT* asks the
// sampler for UINT_MAX attempts, and in SE(3) OMPL's own path-length sampler then hangs. There
// it also drops its unconnected samples when it prunes (OMPL's drop_unconnected_samples_on_prune,
// which a parameter file may turn off again): otherwise a prune takes the samples that left the
// informed set out of its nearest-neighbour structure one at a time, with rebuilds on the way,
// and the solve overran a 0.3 s budget by up to 4.5 s here.
class ProgressSafeBITstar : public og::BITstar {
public:
  explicit ProgressSafeBITstar(const ob::SpaceInformationPtr& si) : og::BITstar(si) {
    setUseKNearest(false);  // the r-disc version, the one OMPL names BITstar
    if (si->getStateSpace()->getType() != ob::STATE_SPACE_REAL_VECTOR) setDropSamplesOnPrune(true);
    for (auto it = plannerProgressProperties_.begin(); it != plannerProgressProperties_.end();) {
      it = it->first == "best cost DOUBLE" ? std::next(it) : plannerProgressProperties_.erase(it);
    }
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const bool positions = si_->getStateSpace()->getType() == ob::STATE_SPACE_REAL_VECTOR;
    if (!positions && pdef_ && !std::dynamic_pointer_cast<const PathLengthObjective>(pdef_->getOptimizationObjective())) {
      OMPL_ERROR("%s: outside a space of positions BIT* needs planner::PathLengthObjective or ClearanceLengthObjective (an "
                 "informed sampler that gives up); with OMPL's own path length objective its sampler does not return in SE(3)",
                 getName().c_str());
      return ob::PlannerStatus::ABORT;
    }
    return og::BITstar::solve(ptc);
  }
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<std::string> ddpPlannerNames() {
  std::vector<std::string> out;
  for (auto s : sampling::allStrategies()) out.push_back(ddpPlannerName(s));
  return out;
}

const std::vector<std::string>& classicPlannerNames() {
  static const std::vector<std::string> names{"RRT", "RRTstar", "PRM", "RRTConnect"};
  return names;
}

const std::vector<std::string>& optimizingPlannerNames() {
  static const std::vector<std::string> names{"InformedRRTstar", "BITstar"};
  return names;
}

const std::vector<std::string>& seededPlannerNames() {
  static const std::vector<std::string> names{"RRTstar-seeded", "InformedRRTstar-seeded", "PRM-seeded"};
  return names;
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> out = ddpPlannerNames();
  out.insert(out.end(), classicPlannerNames().begin(), classicPlannerNames().end());
  out.insert(out.end(), optimizingPlannerNames().begin(), optimizingPlannerNames().end());
  out.insert(out.end(), seededPlannerNames().begin(), seededPlannerNames().end());
  return out;
}

std::string ddpPlannerName(sampling::Strategy strategy) { return kDdpPrefix + std::string(sampling::toString(strategy)); }

bool isDdpPlanner(const std::string& name) { return name.rfind(kDdpPrefix, 0) == 0; }

sampling::Strategy ddpStrategy(const std::string& name) {
  if (!isDdpPlanner(name)) throw std::invalid_argument("\"" + name + "\" is not a DDP planner (ddp-<strategy>)");
  return sampling::strategyFromString(name.substr(std::string(kDdpPrefix).size()));
}

bool isClassicPlanner(const std::string& name) { return contains(classicPlannerNames(), name); }

bool needsModels(const std::string& name) { return isDdpPlanner(name) || contains(seededPlannerNames(), name); }

bool isAnytime(const std::string& name) {
  return name == "RRTstar" || name == "RRTstar-seeded" || name == "InformedRRTstar" || name == "InformedRRTstar-seeded" ||
         name == "BITstar";
}

std::vector<std::string> parsePlannerList(const std::string& list) {
  const std::vector<std::string> known = plannerNames();
  std::vector<std::string> out;
  const auto add = [&](const std::string& name) {
    if (!contains(out, name)) out.push_back(name);
  };
  const auto addAll = [&](const std::vector<std::string>& names) {
    for (const auto& n : names) add(n);
  };
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    if (item == "all") {
      addAll(known);
    } else if (item == "ddp") {
      addAll(ddpPlannerNames());
    } else if (item == "classic") {
      addAll(classicPlannerNames());
    } else if (item == "optimizing") {
      addAll(optimizingPlannerNames());
    } else if (item == "seeded") {
      addAll(seededPlannerNames());
    } else if (item == "RRT*") {
      add("RRTstar");
    } else if (contains(known, item)) {
      add(item);
    } else if (contains(known, kDdpPrefix + item)) {
      add(kDdpPrefix + item);
    } else {
      throw std::invalid_argument("unknown planner \"" + item + "\" (known: " + joined(known) +
                                  "; or all, ddp, classic, optimizing, seeded; DDP strategies may omit the ddp- prefix)");
    }
  }
  if (out.empty()) throw std::invalid_argument("no planner given");
  return out;
}

const char* toString(Simplifier s) {
  switch (s) {
    case Simplifier::Shortcut: return "shortcut";
    case Simplifier::Max: return "max";
  }
  return "?";
}

Simplifier simplifierFromString(const std::string& name) {
  for (Simplifier s : {Simplifier::Shortcut, Simplifier::Max}) {
    if (name == toString(s)) return s;
  }
  throw std::invalid_argument("unknown simplifier \"" + name + "\" (known: shortcut, max)");
}

void to_json(nlohmann::json& j, Simplifier s) { j = toString(s); }

void from_json(const nlohmann::json& j, Simplifier& s) { s = simplifierFromString(j.get<std::string>()); }

double simplifyPath(og::PathGeometric& path, Simplifier simplifier, const ob::GoalPtr& goal,
                    const ob::OptimizationObjectivePtr& objective) {
  const auto t0 = std::chrono::steady_clock::now();
  og::PathSimplifier simplify(path.getSpaceInformation(), goal, objective);
  if (simplifier == Simplifier::Max) {
    simplify.simplifyMax(path);
  } else {
    // The order of PathSimplifier::simplify without its B-spline step.
    bool shorter = true;
    for (int round = 0; round < 5 && shorter && path.getStateCount() > 2; ++round) {
      shorter = simplify.reduceVertices(path);
      simplify.collapseCloseVertices(path);
      shorter = simplify.shortcutPath(path) || shorter;
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string simplifiedName(const std::string& planner) { return planner + "-simplified"; }

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si, const PlannerModels& models) {
  if (!contains(plannerNames(), name)) throw std::invalid_argument("unknown planner \"" + name + "\" (known: " + joined(plannerNames()) + ")");
  if (needsModels(name) && !models.sampler) {
    throw std::invalid_argument("planner " + name + " needs the diffusion models (no sampler given)");
  }
  ob::PlannerPtr p;
  if (isDdpPlanner(name)) {
    sampling::SamplerOptions options = models.options;
    options.strategy = ddpStrategy(name);
    auto ddp = std::make_shared<DdpPlanner>(si, models.sampler);
    ddp->setSamplerOptions(options);
    p = ddp;
  } else if (name == "RRT") {
    p = std::make_shared<og::RRT>(si);
  } else if (name == "RRTstar") {
    p = std::make_shared<og::RRTstar>(si);
  } else if (name == "PRM") {
    p = std::make_shared<og::PRM>(si);
  } else if (name == "RRTConnect") {
    p = std::make_shared<og::RRTConnect>(si);
  } else if (name == "InformedRRTstar") {
    p = std::make_shared<og::InformedRRTstar>(si);
  } else if (name == "BITstar") {
    p = std::make_shared<ProgressSafeBITstar>(si);
  } else {
    sampling::SamplerOptions options = models.options;
    options.strategy = models.seed_strategy;
    auto cache = std::make_shared<DiffusionBatchCache>(si, models.sampler, options);
    if (name == "RRTstar-seeded") {
      p = std::make_shared<SeededRRTstar>(si, cache, models.mix);
    } else if (name == "InformedRRTstar-seeded") {
      // Informed RRT*'s settings (ompl::geometric::InformedRRTstar's constructor): the seed
      // is its first solution, so the informed set shrinks to the seed's ellipsoid at once.
      auto rrt = std::make_shared<SeededRRTstar>(si, cache, models.mix);
      rrt->setAdmissibleCostToCome(true);
      rrt->setInformedSampling(true);
      rrt->setTreePruning(true);
      rrt->setPrunedMeasure(true);
      rrt->setNewStateRejection(false);
      rrt->setSampleRejection(false);
      p = rrt;
    } else {
      p = std::make_shared<SeededPRM>(si, cache, models.mix);
    }
  }
  p->setName(name);
  return p;
}

}  // namespace ompl_ddp::planner
