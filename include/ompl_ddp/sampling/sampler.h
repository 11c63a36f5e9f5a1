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

struct SamplerOptions {
  Strategy strategy{Strategy::CfgDense};
  int horizon{128};  ///< T: paths have T + 1 states
  int samples{5};    ///< n, sampled in one batch; the best is chosen
  /// Denoising steps, strided evenly over the model's K; K (or more) runs the full DDPM.
  /// Each takes 1 + harmonize network evaluations.
  int steps{12};
  /// Strided-update noise: 1 = DDPM posterior variance (ancestral), 0 = deterministic DDIM.
  double eta{1.0};
  /// w in out(0) + w (out(c) - out(0)) for the steps of the upper part of the chain (k >=
  /// guidance_switch (K - 1)), where the path's route forms; late_guidance_scale below, where
  /// its details settle (guidance in an interval, Kynkaanniemi et al. 2024). The defaults, 3
  /// then the paper's 1.2, were chosen on validation queries: models/README.md. guidance_switch
  /// = 0 gives one weight, guidance_scale, throughout.
  double guidance_scale{3.0};
  double late_guidance_scale{1.2};
  double guidance_switch{0.5};  ///< fraction of the chain, in [0, 1]
  /// Scaled return c (see scene/reward.h); unset = the model's default: dense -0.01, sparse 0.
  std::optional<double> return_condition;
  /// First states pinned to the start (five, as for the goal: docs/RESULTS.md, "goal repeats").
  int start_repeats{5};
  int goal_repeats{5};   ///< last states pinned to the goal
  /// w_ee of the end-effector cost; unset = the strategy's default (endEffectorWeight): cg the
  /// paper's 1e-3, cfg-dense+cg and cfg-sparse+cg 3e-5 (chosen on validation queries: at 1e-3
  /// the cost pulls those paths through the obstacle, models/README.md).
  std::optional<double> cost_weight_ee;
  double cost_weight_collision{3e-2};
  double collision_margin{0.03};  ///< metres; the collision cost acts below this clearance
  /// Re-time the sampled path: spread its free states evenly in arc length along the polyline
  /// from the last start state through the sampled states to the first goal state. The
  /// geometric path is unchanged (every new state lies on one of its segments); the model's
  /// uneven timing is removed. A valid path whose re-timed version collides (a new segment cuts
  /// a corner) keeps the model's timing. Off by default: the models' own timing is reported.
  bool retime{false};
  /// Best-of-n: among the valid paths (or, without one, among all) the shortest; false = the
  /// one of the highest dense return (Diffuser's choice, which prefers clearance and so longer
  /// paths). Chosen on validation queries: models/README.md.
  bool prefer_short{true};
  /// Where the reverse process starts, as a fraction of the chain: 1 starts from pure noise at
  /// step K - 1; s < 1 starts at step round(s (K - 1)) from the straight segment from start to
  /// goal (the pinned states in place, the free ones evenly spaced) noised to that step
  /// (SDEdit, Meng et al. 2022): the model keeps what of the segment is free and bends the rest.
  double start_noise{1.0};
  /// Extra passes of each denoising step (RePaint's resampling): the step's result is noised
  /// back to the step's level and denoised again this many times. Costs (1 + harmonize) x the
  /// network passes; 0 = plain sampling.
  int harmonize{3};
  /// Particle resampling (Feynman-Kac steering, Singhal et al. 2025): after every denoising
  /// step but the last two, the n samples are drawn again, with replacement and systematically,
  /// with weights exp(-steer f), f the fraction of the states of a sample's predicted clean path
  /// that are in collision (the sparse reward's -1 states). A sample heading into an obstacle is
  /// replaced by a copy of one that is not; the later steps' noise draws the copies apart again
  /// (the last step adds none, hence not before it). The network and its guidance are
  /// unchanged; no gradient is taken. 0 = off (each sample denoised on its own, the paper's
  /// sampler). The default, 200 (one more colliding state of 129 weighs 4.7 times less), was
  /// chosen on validation queries: models/README.md, "Steering the samples".
  double steer{200.0};
  std::uint64_t seed{0};
};

/// Throws std::invalid_argument naming the option and value for anything unusable.
void validate(const SamplerOptions& options);
/// The guidance weights in words for tables and reports: "w = 1.2", or "w = 3 above 0.5 of the
/// chain, then 1.2".
std::string guidanceText(const SamplerOptions& options);

struct SampleResult {
  std::vector<geometry::Path> paths;  ///< n paths of T + 1 states, unit quaternions
  std::vector<PathMetrics> metrics;
  int best{-1};               ///< valid first, then the highest dense return (or the shortest: prefer_short)
  double denoise_ms{0};       ///< time in the reverse process
  double total_ms{0};         ///< including selection
  int steps_done{0};
  bool stopped{false};        ///< the stop callback ended the reverse process early (paths empty)
};

/// The dense and sparse models of one scene.
struct ModelSet {
  std::shared_ptr<const model::DiffusionModel> dense;
  std::shared_ptr<const model::DiffusionModel> sparse;

  /// Loads DIR/dense.ckpt and DIR/sparse.ckpt (either may be missing, not both) and checks
  /// that both were trained for `scene`.
  static ModelSet loadDirectory(const std::string& dir, const scene::Scene& scene, const std::string& device = "cpu");
  /// The model for a strategy; throws naming the missing file.
  const model::DiffusionModel& forStrategy(Strategy s) const;
};

class DiffusionSampler {
public:
  DiffusionSampler(std::shared_ptr<const scene::CollisionWorld> world, ModelSet models);

  /// Samples options.samples paths from start to goal. `stop` is polled between denoising
  /// steps; when it returns true the result comes back with stopped = true and no paths.
  /// Thread-safe: several threads may sample at once (each call has its own random stream).
  SampleResult sample(const geometry::Pose& start, const geometry::Pose& goal, const SamplerOptions& options,
                      const std::function<bool()>& stop = {}) const;

  const scene::CollisionWorld& world() const { return *world_; }
  const ModelSet& models() const { return models_; }

private:
  std::shared_ptr<const scene::CollisionWorld> world_;
  ModelSet models_;
};

}  // namespace ompl_ddp::sampling
