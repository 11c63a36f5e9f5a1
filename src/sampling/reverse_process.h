// Private to sampling/ (and its tests): the steps of the reverse process, in the order
// DiffusionSampler::sample runs them, as Diffuser keeps apply_conditioning, p_mean_variance
// and p_sample_loop apart. Tensors are (n, D, L) in the model's normalised coordinates, D the
// model's state_dim (7, or 3 for positions only).
#pragma once

#include <torch/torch.h>

#include "model/network.h"
#include "ompl_ddp/model/config.h"
#include "ompl_ddp/geometry/pose.h"
#include "ompl_ddp/model/normalizer.h"
#include "ompl_ddp/model/schedule.h"
#include "ompl_ddp/sampling/cost.h"

namespace ompl_ddp::sampling {

/// The known (inpainted) states of every path: the first `start_repeats` equal the start, the
/// last `goal_repeats` the goal.
struct Conditioning {
  torch::Tensor known;   ///< (1, 1, L) bool
  torch::Tensor values;  ///< (1, D, L) the known states' values, 0 elsewhere
  torch::Tensor mask;    ///< (1, 1, L) float 0/1, the network's mask channel
};

/// `start` and `goal` normalised; their first `dims` coordinates are used.
Conditioning makeConditioning(const geometry::Vector7& start, const geometry::Vector7& goal, int dims, int length,
                              int start_repeats, int goal_repeats);

/// The straight segment between the pinned start and goal states of `c` (1, D, L): the free
/// states evenly spaced from the last start state to the first goal state.
torch::Tensor straightSegment(const Conditioning& c, int start_repeats, int goal_repeats);

/// x with the known states overwritten by their values (Diffuser's apply_conditioning).
torch::Tensor applyConditioning(const torch::Tensor& x, const Conditioning& c);

/// out = out(0) + w (out(c) - out(0)) of the network's prediction (noise, clean path or v: the
/// combination is the same for all three, as each is affine in the others at fixed x) for the
/// n paths in x (n, D, L), both passes in one batched forward of 2n. Without guidance (`cfg`
/// false) a single unconditional pass; at w = 1 the conditioned pass alone. mask: (1, 1, L) known-state mask; scene: (n, C, L) the
/// scene features of a network with scene input (undefined without), scene_code: (1, G) the
/// scene's code of a network that takes one (undefined without); returns (n, D, L) on the CPU.
torch::Tensor guidedPrediction(model::DenoiserImpl& net, const torch::Device& device, const torch::Tensor& x,
                               const torch::Tensor& mask, int k, double condition, double w, bool cfg,
                               const torch::Tensor& scene = {}, const torch::Tensor& scene_code = {});
/// The paths guidedPrediction sends through the network for n paths: 2n with both passes, else n.
std::int64_t guidedBatch(std::int64_t n, double w, bool cfg);

/// x̂_0 from the network's prediction at step k: from eps, (x - sqrt(1 - ab) eps) / sqrt(ab);
/// from v, sqrt(ab) x - sqrt(1 - ab) v; x0 as it is.
torch::Tensor predictedClean(const model::NoiseSchedule& schedule, model::Prediction kind, const torch::Tensor& x,
                             const torch::Tensor& prediction, int k);

/// The mean of the strided reverse update from step k to k_prev (k_prev = -1: to clean data)
/// given the network's prediction: x̂_0 (predictedClean) clipped to [-1, 1], eps made
/// consistent with the clipped x̂_0, then NoiseSchedule::strided's coefficients. The step's
/// noise level sigma is returned through `sigma`.
torch::Tensor reverseMean(const model::NoiseSchedule& schedule, model::Prediction kind, const torch::Tensor& x,
                          const torch::Tensor& prediction, int k, int k_prev, double eta, double& sigma);

/// mu~ = mu - stride * grad J(mu): J and its gradient in world units (metres, quaternion
/// components) mapped back through the normaliser's scale. `stride` = k - k_prev, the chain
/// steps one strided step stands for. With positions only (D = 3) the orientation term is 0:
/// orientations follow from the positions.
torch::Tensor costGuidanceStep(const torch::Tensor& mean, const model::Normalizer& normalizer, const geometry::Pose& goal,
                               const CostWeights& weights, const scene::CollisionWorld& world, double stride);

/// Systematic resampling: n indices into `weights` (non-negative, not all 0), index b taken
/// floor or ceil of n weights[b] / sum times, in order; u in [0, 1) is the one uniform draw.
std::vector<std::int64_t> systematicResample(const std::vector<double>& weights, double u);

}  // namespace ompl_ddp::sampling
