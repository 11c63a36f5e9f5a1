// The planners of the closed-loop runs, as executor callbacks: the five DDP strategies (the
// diffusion sampler, h = 128 states, best of n = 5, positions only) and OMPL's RRT, RRT*, PRM
// and RRTConnect (planner::makePlanner) in the scene's position space with the FCL validity
// checker, each also as "<name>-simplified" (its paths through OMPL's PathSimplifier). One
// clearance margin for all of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ompl_ddp/planner/planner_factory.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/planner/scene_validity.h"
#include "ompl_ddp/sampling/sampler.h"
#include "ompl_ddp/scene/scene.h"
#include "ompl_ddp/sim/executor.h"
#include "ompl_ddp/util/json.h"

namespace ompl_ddp::run {

/// Canonical names: the five strategies (cfg-dense, cfg-sparse, cg, cfg-dense+cg,
/// cfg-sparse+cg), planner::classicPlannerNames() (RRT, RRTstar, PRM, RRTConnect) and the
/// same four simplified (RRT-simplified, ..., planner::simplifiedName).
std::vector<std::string> runPlannerNames();
/// A canonical name for `name`: the canonical ones, "ddp-<strategy>" and "RRT*" (also
/// "RRT*-simplified") are accepted. Throws std::invalid_argument naming the entry and listing
/// the known names.
std::string canonicalRunPlanner(const std::string& name);
/// Comma-separated names as planner::parsePlannerList takes them (groups "ddp", "classic" (the
/// four as they plan), "simplified" (the four simplified), "all"), in canonical run names;
/// duplicates dropped, order kept. Throws like canonicalRunPlanner, also for the seeded
/// planners, which do not run here.
std::vector<std::string> parseRunPlannerList(const std::string& list);
/// True for the five DDP strategies (canonical name).
bool isDiffusionRunPlanner(const std::string& name);
/// True for the classic planners' "-simplified" names.
bool isSimplifiedRunPlanner(const std::string& name);

/// The sampler preset "loop" (sampling/option_table.h): the defaults of RunPlannerOptions, `ddp
/// run` and `ddp experiment`. Why it differs from the sampler's defaults: docs/SAMPLING.md,
/// "Presets".
sampling::SamplerOptions loopSamplerOptions();

struct RunPlannerOptions {
  /// The diffusion sampler's options (horizon h = 128, n = 5, steps, guidance, ...); the
  /// strategy comes from the planner's name. Plan k (0, 1, ...) of a run samples with seed
  /// `seed * 1000 + k`, so replans draw fresh noise and runs with other seeds differ.
  /// Best of n is the valid path of highest dense return here (loopSamplerOptions()), not the
  /// shortest as in open-loop planning: the validity check sees the end-effector point only, and
  /// the shortest valid path grazes obstacles that the arm around it then touches (docs/SIM.md).
  sampling::SamplerOptions sampler{loopSamplerOptions()};
  /// Planning time of the classic planners (s) per plan. RRT* optimises path length for all
  /// of it; RRT, PRM and RRTConnect stop at their first solution.
  double classic_time_s{1.0};
  /// PRM keeps its roadmap from plan to plan (it is a multi-query planner); false builds a new
  /// roadmap every plan.
  bool keep_prm_roadmap{true};
  /// How the "-simplified" planners simplify their paths before they are tracked (its time
  /// counted in the plan's).
  planner::Simplifier simplifier{planner::kDefaultSimplifier};
  /// The clearance (m, >= 0) every planner keeps from the obstacles: the classic planners'
  /// validity checker and motion validator require it (planner::useScene), and a DDP path is
  /// valid in best of n only with it (it replaces sampler.margin). The end effector is a point
  /// (or the scene's sphere); the arm around it is wider (the hand is 6 cm thick), so paths
  /// that graze an obstacle make the arm touch it. Default: planner::kDefaultMargin.
  double margin_m{planner::kDefaultMargin};
  /// Plans per run (>= 1). After that every call returns no path, so the executor stops (after
  /// ExecutorOptions::max_planner_failures calls); why a budget is needed: docs/SIM.md,
  /// "The plan budget".
  int max_plans{50};
  /// Stall detection: when the measured TCP has stayed within stall_distance_m of where it
  /// was stall_plans plans ago, the robot is stopped (by an obstacle, or by a planner that
  /// keeps it in place) and every later call returns no path, as after max_plans.
  /// stall_plans = 0 turns it off.
  int stall_plans{10};
  double stall_distance_m{0.01};
  /// 0: every DDP plan samples sampler.horizon states (the paper's loop). > 0 (default 32): the
  /// horizon shrinks with the distance left, so the plan's time steps keep the first plan's
  /// pace: plan k samples h_k = round(h d_k / d_0) states, at least min_horizon (d = straight
  /// distance from the measured TCP to the goal, d_0 that of the first plan, h = sampler.horizon).
  /// With a fixed h the later plans have time to spare over a short distance, and the local
  /// network fills it with a detour instead of a slow approach (docs/SIM.md). A min_horizon at
  /// or above sampler.horizon keeps every plan at sampler.horizon.
  int min_horizon{32};
};

/// Throws std::invalid_argument naming the option.
void validate(const RunPlannerOptions& options);

/// What a planner did over a run.
struct RunPlannerStats {
  int plans{0};
  /// Plans whose path is valid by the scene's FCL world (point or sphere end effector) with the
  /// margin: for DDP the chosen path of the batch (sampling::PathMetrics::valid), for classic
  /// planners an exact solution.
  int valid_plans{0};
  int failed_plans{0};  ///< no path returned (classic planner without exact solution)
  /// Classic planners: plans from a measured TCP outside the workspace or in collision, which
  /// the planner cannot start from; the path then begins with a step to the nearest free point.
  int projected_starts{0};
  /// Calls refused after max_plans plans or a stall (not counted in plans).
  int refused_calls{0};
  bool stalled{false};          ///< the stall rule stopped the run
  bool budget_exhausted{false}; ///< max_plans stopped the run
};

/// A planner callback for `execute` with its statistics, one object per run (its plan count
/// sets the seeds; PRM's roadmap lives as long as it). The diffusion planner plans from the
/// measured TCP pose to the goal pose in SE(3); the classic ones plan in the scene's position
/// space (planner::makePositionSpace) and turn the hand from the measured orientation to the
/// goal's in proportion to the distance travelled.
OMPL_DDP_JSON_FIELDS(RunPlannerOptions, sampler, classic_time_s, keep_prm_roadmap, simplifier, margin_m, max_plans,
                     stall_plans, stall_distance_m, min_horizon)
OMPL_DDP_JSON_FIELDS(RunPlannerStats, plans, valid_plans, failed_plans, projected_starts, refused_calls, stalled,
                     budget_exhausted)

class RunPlanner {
public:
  /// `sampler` is needed by the DDP strategies only (may be null for classic planners; the
  /// model of the strategy must be in it). `name` as canonicalRunPlanner accepts. Throws
  /// std::invalid_argument for unknown names, bad options or a missing sampler, and
  /// model::CheckpointError when the strategy's model is missing.
  RunPlanner(const std::string& name, const scene::Scene& scene,
             std::shared_ptr<const sampling::DiffusionSampler> sampler, const RunPlannerOptions& options = {});
  ~RunPlanner();
  RunPlanner(const RunPlanner&) = delete;
  RunPlanner& operator=(const RunPlanner&) = delete;

  /// Plans from request.from to request.goal. Empty path = failure.
  sim::PlanResponse plan(const sim::PlanRequest& request);
  /// A callback that calls plan(); it refers to this object, which must outlive its use.
  sim::PlanCallback callback();

  const std::string& name() const;
  bool isDiffusion() const;
  const RunPlannerStats& stats() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ompl_ddp::run
