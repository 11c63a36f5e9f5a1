// Sizes of the temporal U-Net and of its training, as stored in checkpoints.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ompl_ddp::model {

struct NetworkConfig {
  int state_dim{7};             ///< channels: x, y, z, qx, qy, qz, qw
  int base_dim{32};             ///< channels at the finest resolution
  std::vector<int> dim_mults{1, 2, 4};
  int kernel{5};                ///< temporal convolution width
  int groups{8};                ///< GroupNorm groups
  /// An extra input channel marking inpainted (known) states with 1. See TrainConfig::inpaint_prob.
  bool mask_channel{true};

  /// Paths are padded internally to a multiple of this length (one halving per level).
  int lengthMultiple() const { return 1 << (dim_mults.size() - 1); }
};

struct TrainConfig {
  int diffusion_steps{200};
  int batch{32};
  double learning_rate{2e-4};
  double ema_decay{0.995};
  double cond_dropout{0.25};  ///< probability that the return embedding is zeroed (classifier-free guidance)
  /// Probability that a training path pauses at one of its ends: it stays at its start for its
  /// first s states, or at its goal for its last g states (s, g uniform in [1, max_inpaint]),
  /// with the line re-spaced over the other states and the return recomputed. The paused states
  /// are given clean, marked in the mask channel and left out of the loss, so the network learns
  /// the sampler's situation: a start or goal pinned to repeated states, left or reached without
  /// a jump. One end at a time: a training line whose both ends are known is fully determined,
  /// and a model trained that way learns to draw the straight segment between start and goal,
  /// through the obstacle. 0 trains the plain DDPM of the paper.
  double inpaint_prob{0.5};
  int max_inpaint{8};
  /// Of the paused paths, the fraction that pause at both ends (s start and g goal states, the
  /// line re-spaced over the states between). 0 (the default) keeps one end at a time, as above;
  /// a small fraction shows the network the sampler's situation of two pinned ends.
  double pause_both{0.0};
  std::uint64_t seed{0};
};

}  // namespace ompl_ddp::model
