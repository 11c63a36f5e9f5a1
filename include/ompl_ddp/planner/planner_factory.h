// The planners the tools make by name, in one place: DDP with each of its strategies, OMPL's
// RRT, RRT*, PRM and RRTConnect, and RRT* and PRM seeded with diffusion paths; and the path
// simplification their users run after solving. `ddp bench` benchmarks them (every path raw
// and simplified); `ddp run` executes the classic ones on the simulated robot.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include "ompl_ddp/planner/state_samplers.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::planner {

/// "ddp-cfg-dense", "ddp-cfg-sparse", "ddp-cg", "ddp-cfg-dense+cg", "ddp-cfg-sparse+cg".
std::vector<std::string> ddpPlannerNames();
/// "RRT", "RRTstar", "PRM", "RRTConnect".
const std::vector<std::string>& classicPlannerNames();
/// OMPL's optimising planners beyond RRT*: "InformedRRTstar", "BITstar".
const std::vector<std::string>& optimizingPlannerNames();
/// "RRTstar-seeded", "InformedRRTstar-seeded" (SeededRRTstar with Informed RRT*'s settings:
/// informed sampling, tree pruning, admissible cost-to-come), "PRM-seeded".
const std::vector<std::string>& seededPlannerNames();
/// All of the above, in that order.
std::vector<std::string> plannerNames();

/// The DDP planners' name for a strategy: "ddp-" + its name.
std::string ddpPlannerName(sampling::Strategy strategy);
/// True for "ddp-<strategy>" names (the strategy need not exist).
bool isDdpPlanner(const std::string& name);
/// The strategy of a DDP planner's name; throws std::invalid_argument for another name.
sampling::Strategy ddpStrategy(const std::string& name);
bool isClassicPlanner(const std::string& name);
/// DDP and the seeded planners sample diffusion paths: they need the models.
bool needsModels(const std::string& name);
/// RRT*, Informed RRT*, BIT* and the seeded RRT*s improve their solution for the whole time budget.
bool isAnytime(const std::string& name);

/// Comma-separated names: the known ones, a strategy without its "ddp-" prefix, "RRT*" for
/// RRTstar, or the groups "ddp" (the five strategies), "classic", "optimizing", "seeded" and "all". Blanks
/// around names are ignored; duplicates are dropped, the order is kept. Throws
/// std::invalid_argument naming an unknown entry and listing the known names, or for an empty list.
std::vector<std::string> parsePlannerList(const std::string& list);

/// How a solution path is simplified after solving, with OMPL's PathSimplifier.
enum class Simplifier {
  /// Shortcutting only: reduceVertices, collapseCloseVertices and shortcutPath, repeated while
  /// they shorten the path (at most 5 rounds); the path stays a polyline with corners.
  Shortcut,
  /// PathSimplifier::simplifyMax: the shortcutting above and B-spline smoothing of the corners,
  /// what SimpleSetup::simplifySolution() does.
  Max,
};
/// "shortcut", "max".
const char* toString(Simplifier s);
/// Throws std::invalid_argument naming the entry and the known names.
Simplifier simplifierFromString(const std::string& name);
/// By name; reading an unknown name throws like simplifierFromString.
void to_json(nlohmann::json& j, Simplifier s);
void from_json(const nlohmann::json& j, Simplifier& s);
/// The simplifier `ddp bench` and the "-simplified" run planners use unless told otherwise
/// (chosen by measurement: docs/PLANNER.md, "Simplification").
inline constexpr Simplifier kDefaultSimplifier = Simplifier::Max;

/// Simplifies `path` in place, keeping it valid under its SpaceInformation's checkers; `goal`
/// and `objective` (either may be null) are PathSimplifier's (a goal region lets it move the
/// path's end within the region; the objective decides which shortcuts are improvements).
/// Returns the seconds it took.
double simplifyPath(ompl::geometric::PathGeometric& path, Simplifier simplifier, const ompl::base::GoalPtr& goal = nullptr,
                    const ompl::base::OptimizationObjectivePtr& objective = nullptr);
/// The name of a planner's simplified paths in tables and run-planner lists: "RRTConnect-simplified".
std::string simplifiedName(const std::string& planner);

/// What the DDP and the seeded planners are made with.
struct PlannerModels {
  std::shared_ptr<const sampling::DiffusionSampler> sampler;  ///< needed by DDP and the seeded planners
  /// The DDP planners' options (the strategy comes from the name); also the seeded planners'
  /// batch, sampled with `seed_strategy`.
  sampling::SamplerOptions options;
  sampling::Strategy seed_strategy{sampling::Strategy::Cg};
  DiffusionSamplingMix mix;  ///< of the seeded planners' samplers
};

/// A new planner of that (canonical) name for `si`, named so (setName). Throws
/// std::invalid_argument for an unknown name, or when a planner that needs the models gets no
/// sampler; the planners' own constructors and option checks throw as they do.
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si,
                                   const PlannerModels& models = {});

}  // namespace ompl_ddp::planner
