// The reverse diffusion process that turns a trained model into a planner: inpainting of the
// start and goal states, classifier-free guidance on the return, cost guidance, the five
// strategies of the paper, fewer-step (strided) sampling and best-of-n selection.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/model/model.h"
#include "ompl_ddp/sampling/cost.h"
#include "ompl_ddp/sampling/evaluate.h"
#include "ompl_ddp/scene/distance_grid.h"
#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::sampling {

enum class Strategy {
  CfgDense,     ///< "cfg-dense": dense-return model, classifier-free guidance
  CfgSparse,    ///< "cfg-sparse": sparse-return model, classifier-free guidance
  Cg,           ///< "cg": unconditional model + cost guidance (end-effector and collision cost)
  CfgDenseCg,   ///< "cfg-dense+cg": cfg-dense + end-effector cost guidance
  CfgSparseCg,  ///< "cfg-sparse+cg": cfg-sparse + end-effector cost guidance
};

const char* toString(Strategy s);
/// Throws std::invalid_argument listing the valid names.
Strategy strategyFromString(const std::string& name);
std::vector<Strategy> allStrategies();
/// The model a strategy samples from.
scene::RewardType modelFor(Strategy s);

struct SamplerOptions;
/// The end-effector cost weight the sampler uses: SamplerOptions::cost_weight_ee, or the
/// strategy's default when unset (0 for the strategies without the cost).
double endEffectorWeight(const SamplerOptions& options);
/// The collision cost weight the sampler uses: SamplerOptions::cost_weight_collision, or the
/// strategy's default when unset (cg 3e-2, the others 0).
double collisionWeight(const SamplerOptions& options);

/// The sampler's options. Each field is described, with its range, once: in the option table
/// (sampling/option_table.cpp; `ddp info --parameters` prints it, docs/SAMPLING.md holds it).
/// The defaults were chosen on validation queries (models/README.md).
struct SamplerOptions {
  Strategy strategy{Strategy::CfgDense};
  int horizon{128};
  int samples{5};
  int steps{12};
  double eta{1.0};
  double guidance_scale{3.0};
  double late_guidance_scale{1.2};
  double guidance_switch{0.5};
  std::optional<double> return_condition;  ///< unset: defaultReturnCondition of the model's reward
  int start_repeats{5};
  int goal_repeats{5};
  std::optional<double> cost_weight_ee;  ///< unset: the strategy's (endEffectorWeight)
  std::optional<double> cost_weight_collision;  ///< unset: the strategy's (collisionWeight)
  double collision_margin{0.03};
  double margin{0.0};
  bool retime{false};
  bool prefer_short{true};
  double start_noise{1.0};
  bool route_start{false};
  double route_clearance{0.025};
  int harmonize{3};
  double steer{200.0};
  bool distilled{false};
  std::uint64_t seed{0};
};

/// The scaled return a model is conditioned on when SamplerOptions::return_condition is unset:
/// dense -0.01 (a path that keeps off the obstacles), sparse 0 (one that never touches them).
double defaultReturnCondition(scene::RewardType reward);

/// Throws std::invalid_argument naming the option and value for anything unusable.
void validate(const SamplerOptions& options);
/// The guidance weights in words for tables and reports: "w = 1.2", or "w = 3 above 0.5 of the
/// chain, then 1.2".
std::string guidanceText(const SamplerOptions& options);

/// Where one call's time went (ms) and the network work it took: the profile of a query.
struct SampleProfile {
  double setup_ms{0};           ///< conditioning, the initial noise, the scene grid's tensor
  double network_ms{0};         ///< the network's forward passes (both halves of a guided pass)
  double update_ms{0};          ///< x̂0, the strided update and its noise, inpainting, re-noising
  double cost_guidance_ms{0};   ///< FCL distances and the cost's gradient
  double steering_ms{0};        ///< particle resampling: the predicted paths' collision checks
  double scene_features_ms{0};  ///< a model with scene input: the grid read at the estimate
  double decode_ms{0};          ///< the paths out of the tensor
  double scoring_ms{0};         ///< FCL checks of every path and best of n
  int network_passes{0};        ///< forward calls
  std::int64_t network_paths{0};  ///< paths through the network over all passes (2n a guided pass)
};

struct SampleResult {
  std::vector<geometry::Path> paths;  ///< n paths of T + 1 states, unit quaternions
  std::vector<PathMetrics> metrics;
  int best{-1};               ///< valid first, then the highest dense return (or the shortest: prefer_short)
  double denoise_ms{0};       ///< time in the reverse process
  double total_ms{0};         ///< including selection
  int steps_done{0};
  bool stopped{false};        ///< the stop callback ended the reverse process early (paths empty)
  SampleProfile profile;
};

/// The dense and sparse models of one scene.
struct ModelSet {
  std::shared_ptr<const model::DiffusionModel> dense;
  std::shared_ptr<const model::DiffusionModel> sparse;
  /// The distilled dense model (sampling/distill.h), when the directory has one.
  std::shared_ptr<const model::DiffusionModel> fast;

  /// Loads DIR/dense.ckpt and DIR/sparse.ckpt (either may be missing, not both), and
  /// DIR/fast.ckpt where it exists, and checks that all were trained for `scene`.
  static ModelSet loadDirectory(const std::string& dir, const scene::Scene& scene, const std::string& device = "cpu");
  /// The same without a scene: the models are checked against one later (checkScene).
  static ModelSet loadDirectory(const std::string& dir, const std::string& device = "cpu");
  /// Every model it holds plans in any scene of its workspace (model::ModelScope::Workspace).
  bool anyScene() const;
  /// The model for a strategy, the distilled one for a strategy of the dense model when
  /// `distilled`; throws naming the missing file.
  const model::DiffusionModel& forStrategy(Strategy s, bool distilled = false) const;
};

class DiffusionSampler {
public:
  /// A model with scene input (the general model) gets the world's distance grid over its
  /// workspace, computed here once.
  DiffusionSampler(std::shared_ptr<const scene::CollisionWorld> world, ModelSet models);

  /// Samples options.samples paths from start to goal. `stop` is polled between denoising
  /// steps; when it returns true the result comes back with stopped = true and no paths.
  /// Thread-safe: several threads may sample at once (each call has its own random stream).
  SampleResult sample(const geometry::Pose& start, const geometry::Pose& goal, const SamplerOptions& options,
                      const std::function<bool()>& stop = {}) const;

  const scene::CollisionWorld& world() const { return *world_; }
  const ModelSet& models() const { return models_; }

  /// The distance grid a model with scene input reads; nullptr for a model without.
  const scene::DistanceGrid* sceneGrid(const model::DiffusionModel& model) const;

private:
  std::shared_ptr<const scene::CollisionWorld> world_;
  ModelSet models_;
  std::shared_ptr<const scene::DistanceGrid> dense_grid_, sparse_grid_, fast_grid_;
};

}  // namespace ompl_ddp::sampling
