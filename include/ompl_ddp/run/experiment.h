// The paper's real-world experiment in simulation: the simulated Panda executes start/goal
// pairs of each scene with every planner and several seeds in the receding-horizon loop. Its
// tables, data files and figures: run/experiment_tables.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ompl_ddp/run/closed_loop.h"
#include "ompl_ddp/run/run_planners.h"
#include "ompl_ddp/scene/scene.h"
#include "ompl_ddp/sim/execution_io.h"
#include "ompl_ddp/sim/executor.h"
#include "ompl_ddp/sim/frames.h"
#include "ompl_ddp/sim/panda_model.h"

namespace ompl_ddp::run {

struct ExperimentOptions {
  std::string scene_dir{"config/scenes"};     ///< holds <scene>.yaml
  std::vector<std::string> scenes{"scn1", "scn2"};
  std::string models_root{"models"};          ///< holds <scene>/dense.ckpt and <scene>/sparse.ckpt
  std::vector<std::string> planners;          ///< canonical names (parseRunPlannerList)
  /// Start/goal pairs per scene, in [1, 1000]: the scene's queries first, then crossing queries
  /// (sampling::crossingQueries with query_seed, in the world of pair_clearance_m), keeping only
  /// those whose start and goal the arm reaches (IK) without touching an obstacle.
  int pairs{3};
  /// The clearance (m) the crossing pairs' start and goal keep from the obstacles; < 0 (default):
  /// the planners' margin (planner.margin_m), so that every planner can start and end there. A
  /// fixed value keeps the pairs the same when the margin changes.
  double pair_clearance_m{-1.0};
  int seeds{2};                   ///< runs per pair and planner, in [1, 1000]: seeds seed, seed + 1, ...
  std::uint64_t seed{1};
  std::uint64_t query_seed{1};
  RunPlannerOptions planner{};
  /// Tracks the planned orientation (track_orientation), so a turning hand shows in the loop.
  sim::ExecutorOptions executor = [] {
    sim::ExecutorOptions o;
    o.track_orientation = true;
    return o;
  }();
  sim::PandaModelOptions model{};
  /// Planners whose first run in each scene (first pair, first seed) is recorded and filmed.
  std::vector<std::string> frame_planners;
  sim::FrameOptions frames{};
  std::string device{"cpu"};
  bool progress{true};
  std::string command;  ///< quoted in the document
};

OMPL_DDP_JSON_FIELDS(ExperimentOptions, scene_dir, scenes, models_root, planners, pairs, pair_clearance_m, seeds, seed, query_seed, planner,
                     executor, model, frame_planners, frames, device, progress, command)

/// Throws std::invalid_argument naming the option.
void validate(const ExperimentOptions& options);

struct ExperimentScene {
  scene::Scene scene;
  std::vector<scene::Query> pairs;
  std::vector<std::string> models;  ///< "path (K = .., .. parameters, .. training steps)"
  std::vector<std::string> notes;   ///< e.g. planners skipped for a missing model
};

struct ExperimentResult {
  ExperimentOptions options;
  std::vector<ExperimentScene> scenes;
  std::vector<ClosedLoopRun> runs;  ///< logs dropped
  std::vector<sim::FrameSheet> frames;
  double seconds{0};
};

/// Runs every scene x pair x planner x seed. A planner whose model is missing in a scene is
/// skipped with a note; a run that fails (e.g. no IK solution) is kept with its error.
/// Throws std::invalid_argument for bad options or unreadable scenes, before any run.
ExperimentResult runExperiment(const ExperimentOptions& options);

}  // namespace ompl_ddp::run
